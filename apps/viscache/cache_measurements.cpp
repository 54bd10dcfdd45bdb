#include "cache_measurements.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

#include "json_report.h"
#include "viscache/cache/refinement_loop.h"
#include "viscache/analysis/ray_workload.h"
#include "viscache/cache/path_extension.h"
#include "viscache/cache/query.h"
#include "viscache/cache/record_grid.h"
#include "viscache/render/cache_backend.h"
#include "viscache/scene/light_sampler.h"
#include "viscache/util/error.h"
#include "viscache/util/rng.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json phasesJson(const std::vector<StepTimings>& t) {
    auto med = [&](double StepTimings::*field) {
        std::vector<double> v;
        for (const StepTimings& s : t) v.push_back(s.*field);
        return median(v);
    };
    return {{"find_records_i_j", med(&StepTimings::findRecords)},
            {"place_record_k", med(&StepTimings::placeRecord)},
            {"update_kd_tree", med(&StepTimings::updateIndex)},
            {"mark_old_neighbours", med(&StepTimings::markNeighbours)},
            {"find_new_neighbours", med(&StepTimings::findNeighbours)},
            {"render_paraboloid", med(&StepTimings::renderMap)},
            {"compute_correlation", med(&StepTimings::correlation)}};
}

/// Median seconds of `repetitions` timed runs of `work` (after one untimed warm-up run).
template <typename Work>
double medianSeconds(int repetitions, Work&& work) {
    std::vector<double> seconds;
    for (int rep = 0; rep <= repetitions; ++rep) {
        auto t0 = std::chrono::steady_clock::now();
        work();
        if (rep > 0) seconds.push_back(secondsSince(t0));
    }
    return median(seconds);
}

/// Cached light samples against Embree's shadow rays on the same light samples: one per path
/// vertex (a light picked by power, a point on it, as the path tracer samples them), those
/// below the vertex's surface left out as the path tracer leaves them out.
struct LightSampleRun {
    size_t samples = 0;
    double embreeSeconds = 0, cacheSeconds = 0;
    double exactFraction = 0;  ///< of the cached ones, answered by an exact ray after all
    double agreement = 0;      ///< fraction whose cached answer rounds to the exact one
};

LightSampleRun runLightSamples(const EmbreeScene& accel, VisibilityCache& cache,
                               const RecordGrid& grid, const std::vector<PathVertex>& vertices,
                               int repetitions) {
    LightSampleRun run;
    const Scene& scene = accel.scene();
    if (scene.lights.empty()) return run;
    const LightSampler sampler(scene.lights);
    std::vector<ShadowQuery> queries;
    queries.reserve(vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i) {
        Rng rng(hashSeed(i, 0x5a4d));
        float pmf = 0.0f;
        const size_t light = sampler.sampleIndex(rng.nextFloat(), &pmf);
        if (!(pmf > 0.0f)) continue;
        const PathVertex& v = vertices[i];
        auto ls = scene.lights[light]->sampleLi(v.p, rng.next2D());
        if (!ls || !(ls->pdf > 0.0f) || dot(ls->wi, v.n) <= 0.0f) continue;
        queries.push_back(
            {v.p, v.n, ls->wi, int(v.depth), ls->distance, rng.nextFloat(), uint32_t(light)});
    }
    run.samples = queries.size();
    if (queries.empty()) return run;
    const size_t n = queries.size();
    std::vector<float> exact(n), cached(n);
    const ExactVisibility embree(accel);
    run.embreeSeconds = medianSeconds(repetitions, [&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const auto& r) {
            for (size_t i = r.begin(); i < r.end(); ++i)
                exact[i] = embree.lightVisibility(queries[i]);
        });
    });
    CacheBackendSettings settings;
    settings.fromBounce = 1;
    settings.shadows = CachedShadows::kAll;  // every vertex's test from the cache, measured
    const CacheBackend backend(accel, cache, grid, settings);
    // In batches of a tile's size, as cache-path asks them.
    run.cacheSeconds = medianSeconds(repetitions, [&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const auto& r) {
            backend.lightVisibilities(&queries[r.begin()], r.size(), &cached[r.begin()]);
        });
    });
    const LookupStats stats = backend.lookupStats();
    run.exactFraction =
        stats.lightSamples ? double(stats.lightSamplesExact) / stats.lightSamples : 0;
    size_t agree = 0;
    for (size_t i = 0; i < n; ++i) agree += (cached[i] >= 0.5f) == (exact[i] >= 0.5f);
    run.agreement = double(agree) / double(n);
    return run;
}

}  // namespace

BuiltCache buildCacheTimed(const EmbreeScene& accel, const PerspectiveCamera& camera,
                           const CacheConfig& config, uint64_t seed) {
    BuiltCache built;
    auto t0 = std::chrono::steady_clock::now();
    built.cache = std::make_unique<VisibilityCache>(config);
    built.allocateSeconds = secondsSince(t0);
    built.refiner = std::make_unique<CacheRefiner>(accel, *built.cache, seed);
    built.phases = built.refiner->build(camera);
    built.buildSeconds = secondsSince(t0);
    return built;
}

nlohmann::json buildJson(const BuiltCache& built) {
    return {{"build_s", built.buildSeconds},
            {"build_phases_s",
             {{"allocate", built.allocateSeconds},
              {"distribute", built.phases.distribute},
              {"render_maps", built.phases.renderMaps},
              {"link", built.phases.link},
              {"correlation", built.phases.correlation}}}};
}

nlohmann::json measureRefinement(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 BuiltCache& built, int steps, uint64_t seed) {
    VisibilityCache& cache = *built.cache;
    // Utility is gathered like a renderer would between frames (cache/refinement_loop.h).
    RefineLoopResult loop = runRefinementLoop(accel, camera, cache, *built.refiner, steps, seed);
    std::vector<double> stepMs;
    for (const StepTimings& t : loop.timings) stepMs.push_back(t.total());
    nlohmann::json variance = nlohmann::json::array();
    for (int s = 0; s < steps; s += 50)
        variance.push_back({{"step", s}, {"gamma_variance", loop.gammaVariance[size_t(s)]}});
    ImportanceSummary last = updateImportance(cache);
    variance.push_back({{"step", steps}, {"gamma_variance", last.variance}});
    return {
        {"steps", steps},
        {"failed_placements", loop.failedPlacements},
        {"step_ms_median", median(stepMs)},
        {"step_ms_p95", quantile(stepMs, 0.95)},
        {"phases_ms", phasesJson(loop.timings)},
        {"gamma_variance", variance},
        {"utility_gathering_s", loop.utilitySeconds},
        {"utility", fmt::format("every {} steps: decay x{}, then {} camera paths credit 1/depth",
                                kStepsPerFrame, kUtilityDecay, kUtilityPathsPerFrame)},
    };
}

nlohmann::json measureVisibility(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 const VisibilityCache& cache, size_t pairCount, uint64_t seed) {
    // Endpoint pairs: vertices of independent camera paths that face each other.
    std::vector<PathVertex> vertices =
        makeCameraPathVertices(accel, camera, 4 * pairCount, hashSeed(seed, 0x9a1));
    if (vertices.empty()) throw Error("bench visibility: no camera ray hits the scene");
    std::vector<std::pair<uint32_t, uint32_t>> pairs;
    Rng rng(hashSeed(seed, 0xfa1));
    for (size_t tries = 0; pairs.size() < pairCount && tries < 100 * pairCount; ++tries) {
        uint32_t a = rng.nextUint() % vertices.size(), b = rng.nextUint() % vertices.size();
        Vec3 ab = vertices[b].p - vertices[a].p;
        if (lengthSquared(ab) < sqr(4.0f * accel.epsilon())) continue;
        if (dot(vertices[a].n, ab) > 0 && dot(vertices[b].n, -ab) > 0) pairs.emplace_back(a, b);
    }
    if (pairs.empty()) throw Error("bench visibility: no facing surface pairs found");

    std::vector<int8_t> exact(pairs.size());
    tbb::parallel_for(size_t(0), pairs.size(), [&](size_t i) {
        const PathVertex& a = vertices[pairs[i].first];
        const PathVertex& b = vertices[pairs[i].second];
        exact[i] = accel.visibleBetween(a.p, a.n, b.p, b.n);
    });
    const double n = double(pairs.size());
    const size_t visible = size_t(std::count(exact.begin(), exact.end(), int8_t(1)));

    // One query form against the exact answers; a visibility of at least 0.5 counts as
    // visible, and a pair no record captures counts as visible.
    auto evaluate = [&](bool bothEnds) {
        std::vector<float> answer(pairs.size());
        auto t0 = std::chrono::steady_clock::now();
        tbb::parallel_for(size_t(0), pairs.size(), [&](size_t i) {
            const PathVertex& a = vertices[pairs[i].first];
            const PathVertex& b = vertices[pairs[i].second];
            answer[i] = bothEnds ? cachedVisibilityBothEnds(cache, a.p, a.n, b.p, b.n).visibility
                                 : cachedVisibility(cache, b.p, b.n, a.p, a.n).visibility;
        });
        const double seconds = secondsSince(t0);
        size_t agree = 0, falseOccluded = 0, falseVisible = 0, uncovered = 0;
        for (size_t i = 0; i < pairs.size(); ++i) {
            uncovered += answer[i] < 0.0f;
            bool c = answer[i] < 0.0f || answer[i] >= 0.5f;
            agree += c == bool(exact[i]);
            falseOccluded += exact[i] && !c;
            falseVisible += !exact[i] && c;
        }
        return nlohmann::json{{"agreement", agree / n},
                              {"false_occluded", falseOccluded / n},
                              {"false_visible", falseVisible / n},
                              {"uncovered", uncovered / n},
                              {"mqueries_s", n / seconds * 1e-6}};
    };
    return {
        {"pairs", pairs.size()},
        {"exact_visible_fraction", visible / n},
        {"both_ends", evaluate(true)},
        {"one_end", evaluate(false)},
        {"query",
         "both_ends: the mean of the answers of the 3 highest-w records near each endpoint; "
         "one_end: those near endpoint b only, as for a VPL; visibility >= 0.5 is visible; "
         "uncovered pairs count as visible"},
    };
}

nlohmann::json measureThroughput(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, size_t vertexCount, int repetitions,
                                 uint64_t seed) {
    RecordGrid grid(cache);
    PathExtender extender(accel, cache, grid);

    // The same real path vertices and sampled directions for every method.
    std::vector<PathVertex> vertices =
        makeCameraPathVertices(accel, camera, vertexCount, hashSeed(seed, 0x7e1));
    const size_t n = vertices.size();
    if (n == 0) throw Error("bench throughput: no camera ray hits the scene");
    std::vector<uint8_t> embreeHit(n), marchHit(n);
    std::vector<Vec3> embreeP(n);

    // Embree: closest hit with the attributes an integrator needs (position, shading normal,
    // material, uv), as EmbreeScene::intersect always computes them.
    double embree = medianSeconds(repetitions, [&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const auto& r) {
            for (size_t i = r.begin(); i < r.end(); ++i) {
                const PathVertex& v = vertices[i];
                SurfaceHit hit;
                embreeHit[i] =
                    accel.intersect(Ray{accel.offsetOrigin(v.p, v.n, v.next), v.next}, &hit);
                embreeP[i] = hit.p;
            }
        });
    });
    auto cached = [&](LookupMode mode, std::vector<uint8_t>& found, std::vector<Vec3>* where) {
        return medianSeconds(repetitions, [&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const auto& r) {
                for (size_t i = r.begin(); i < r.end(); ++i) {
                    const PathVertex& v = vertices[i];
                    CachedHit hit;
                    // Record choice from a per-vertex hash: no RNG state in the timed loop.
                    float u = float(hashSeed(i) >> 40) * 0x1p-24f;
                    found[i] = extender.extend(v.p, v.n, v.next, u, mode, &hit);
                    if (where) (*where)[i] = hit.surface.p;
                }
            });
        });
    };
    // Snap in batches, as the integrator will issue them (see PathExtender::snapBatch).
    std::vector<PathExtender::Query> queries(n);
    for (size_t i = 0; i < n; ++i)
        queries[i] = {vertices[i].p, vertices[i].n, vertices[i].next,
                      float(hashSeed(i) >> 40) * 0x1p-24f};
    std::vector<CachedHit> snapHits(n);
    std::unique_ptr<bool[]> snapFound(new bool[n]);
    // Seconds per batched snap of every vertex, and how the snaps went: the fraction that an
    // exact ray answered (no record captured the direction, or the check refused the
    // vertex), and of those both found, the fraction within 5% of the exact hit's distance
    // of it (information, not a speed figure).
    struct SnapRun {
        double seconds, exactFraction, within5;
    };
    auto snapRun = [&](LookupMode mode) {
        SnapRun run;
        run.seconds = medianSeconds(repetitions, [&] {
            tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const auto& r) {
                extender.snapBatch(&queries[r.begin()], r.size(), &snapHits[r.begin()],
                                   &snapFound[r.begin()], mode);
            });
        });
        size_t exact = 0, bothHit = 0, within = 0;
        for (size_t i = 0; i < n; ++i) {
            exact += snapFound[i] && snapHits[i].record == kInvalidId;
            if (!embreeHit[i] || !snapFound[i]) continue;
            ++bothHit;
            within += distance(embreeP[i], snapHits[i].surface.p) <
                      0.05f * distance(vertices[i].p, embreeP[i]) + 1e-3f;
        }
        run.exactFraction = double(exact) / double(n);
        run.within5 = bothHit ? double(within) / double(bothHit) : 0.0;
        return run;
    };
    const SnapRun paper = snapRun(LookupMode::kSnapPaper);
    const LightSampleRun light = runLightSamples(accel, cache, grid, vertices, repetitions);
    const double lightMr = double(light.samples) * 1e-6;
    const SnapRun checked = snapRun(LookupMode::kSnap);
    const double snap = checked.seconds;
    double march = cached(LookupMode::kMarch, marchHit, nullptr);
    const double mr = double(n) * 1e-6;
    return {
        {"vertices", n},
        {"repetitions", repetitions},
        {"threads", workerThreads()},
        {"embree_mrays_s", mr / embree},
        {"cache_snap_mrays_s", mr / snap},
        {"cache_march_mrays_s", mr / march},
        {"ratio_snap", embree / snap},
        {"ratio_march", embree / march},
        {"grid_cells", grid.cellCount()},
        // Thread time per lookup (each of the threads answers its share): what `render
        // --stats` measures inside cache-path as lookup_ns.
        {"lookup_ns",
         {{"snap", 1e3 * workerThreads() / (mr / snap)},
          {"snap_paper", 1e3 * workerThreads() / (mr / paper.seconds)},
          {"embree", 1e3 * workerThreads() / (mr / embree)},
          {"light_sample",
           light.samples ? 1e3 * workerThreads() * light.cacheSeconds / lightMr : 0.0},
          {"embree_shadow",
           light.samples ? 1e3 * workerThreads() * light.embreeSeconds / lightMr : 0.0}}},
        {"light_samples", light.samples},
        {"ratio_light_sample",
         light.cacheSeconds > 0 ? light.embreeSeconds / light.cacheSeconds : 0.0},
        {"light_sample_bvh_fallback_fraction", light.exactFraction},
        {"light_sample_agreement", light.agreement},
        {"snap_bvh_fallback_fraction", checked.exactFraction},
        {"snap_within_5_percent_of_exact", checked.within5},
        {"cache_snap_paper_mrays_s", mr / paper.seconds},
        {"ratio_snap_paper", embree / paper.seconds},
        {"snap_paper_bvh_fallback_fraction", paper.exactFraction},
        {"snap_paper_within_5_percent_of_exact", paper.within5},
        {"workload",
         "camera-path vertices (bounces 1-3) and their cosine-sampled directions; "
         "every method returns position, shading normal, material and uv; one light sample per "
         "vertex (light by power, point on it) for Embree shadow rays and cached light samples"},
    };
}

}  // namespace viscache::cli
