// The path tracer over the cached backend (SPEC 7-8): oracle mode must converge to `path`.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

#include "support/cache_config.h"
#include "support/film_helpers.h"
#include "viscache/cache/path_extension.h"
#include "viscache/cache/refinement.h"
#include "viscache/render/cache_backend.h"
#include "viscache/render/cache_path_tracer.h"
#include "viscache/render/path_tracer.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/util/frame.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

struct CornellWithCache {
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera{scene.camera, 32, 32};
    VisibilityCache cache{test::cacheConfig(300, 64)};
    std::unique_ptr<RecordGrid> grid;

    CornellWithCache() {
        CacheRefiner(accel, cache, 2).build(camera);
        grid = std::make_unique<RecordGrid>(cache);
    }
    Film render(const VisibilityBackend* backend, int spp, uint64_t seed) {
        PathTracerSettings s;
        s.maxDepth = 5;
        PathTracer pt(accel, camera, s, backend);
        return test::renderPasses(pt, camera.width(), camera.height(), spp, seed);
    }
};

using test::meanOf;
using test::rmseBetween;

// Oracle mode replaces every cache lookup by an exact ray, all else unchanged: its difference
// from `path` must be noise, shrinking like 1/sqrt(spp), not a bias that stays.
TEST(CachePath, OracleConvergesToPath) {
    CornellWithCache c;
    CacheBackendSettings settings;
    settings.fromBounce = 1;
    settings.lookup = LookupMode::kOracle;
    CacheBackend oracle(c.accel, c.cache, *c.grid, settings);
    double d16 = rmseBetween(c.render(&oracle, 16, 1), c.render(nullptr, 16, 2));
    double d256 = rmseBetween(c.render(&oracle, 256, 3), c.render(nullptr, 256, 4));
    EXPECT_LT(d256, 0.4 * d16) << "d16 " << d16 << " d256 " << d256;
}

// Snapping is biased (the record sees the scene from a slightly different point), but the
// image stays close to the reference and every record that answered gains utility.
TEST(CachePath, SnapStaysCloseToPathAndCountsUtility) {
    CornellWithCache c;
    CacheBackendSettings settings;
    settings.fromBounce = 1;
    CacheBackend snap(c.accel, c.cache, *c.grid, settings);
    Film cached = c.render(&snap, 64, 5);
    Film exact = c.render(nullptr, 64, 6);
    Color a = meanOf(cached), b = meanOf(exact);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.15f * b[k]) << "channel " << k;
    snap.flushUtility();  // lookups tally per thread until then
    float utility = 0.0f;
    for (uint32_t s : c.cache.liveSlots()) utility += c.cache.utility(s);
    EXPECT_GT(utility, 0.0f);
}

// SPEC 5: every cached vertex credits its record 1 / bounce. Lookups tally on the threads
// that run them; after flushUtility each record holds exactly its credits, from every thread.
TEST(CachePath, FlushedUtilityIsOneOverBouncePerCachedVertex) {
    CornellWithCache c;
    CacheBackendSettings settings;
    settings.fromBounce = 1;
    CacheBackend backend(c.accel, c.cache, *c.grid, settings);
    constexpr int kBatches = 64;
    constexpr size_t kBatch = 512;
    auto queriesOf = [](int b) {
        Rng rng(hashSeed(11, uint64_t(b)));
        std::vector<ExtensionQuery> queries(kBatch);
        for (size_t i = 0; i < kBatch; ++i) {
            // Points on the floor of the box, looking up into the room.
            Vec3 p(0.05f + 0.45f * rng.nextFloat(), 0.0f, 0.05f + 0.45f * rng.nextFloat());
            Vec3 dir = normalize(Vec3(rng.nextFloat() - 0.5f, 1.0f, rng.nextFloat() - 0.5f));
            queries[i] = {p, Vec3(0, 1, 0), dir, 1 + int(i % 3), false, rng.nextFloat()};
        }
        return queries;
    };
    // What each record must gain: the records that answer the same lookups one thread
    // asks directly (BVH fallbacks answer without a record and earn nothing).
    PathExtender extender(c.accel, c.cache, *c.grid);
    std::vector<double> expected(c.cache.capacity(), 0.0), before(c.cache.capacity(), 0.0);
    double credited = 0.0;
    uint64_t exactAnswers = 0;
    for (int b = 0; b < kBatches; ++b) {
        const std::vector<ExtensionQuery> queries = queriesOf(b);
        // The first cached bounce is a checked snap, deeper ones the paper's (checkedBounces).
        std::vector<CachedHit> hits(kBatch);
        std::unique_ptr<bool[]> found(new bool[kBatch]);
        for (size_t i = 0; i < kBatch; ++i) {
            const ExtensionQuery& q = queries[i];
            const PathExtender::Query asked{q.p, q.ng, q.dir, q.u};
            const bool checked = q.bounce < settings.fromBounce + settings.checkedBounces;
            extender.snapBatch(&asked, 1, &hits[i], &found[i],
                               checked ? LookupMode::kSnap : LookupMode::kSnapPaper);
        }
        for (size_t i = 0; i < kBatch; ++i) {
            exactAnswers += found[i] && hits[i].record == kInvalidId;
            if (found[i] && hits[i].record != kInvalidId) {
                expected[hits[i].record] += 1.0 / queries[i].bounce;
                credited += 1.0 / queries[i].bounce;
            }
        }
    }
    EXPECT_GT(credited, 1000.0);
    for (uint32_t s : c.cache.liveSlots()) before[s] = c.cache.utility(s);

    tbb::parallel_for(0, kBatches, [&](int b) {
        const std::vector<ExtensionQuery> queries = queriesOf(b);
        std::vector<SurfaceHit> hits(kBatch);
        std::unique_ptr<bool[]> found(new bool[kBatch]);
        backend.nextVertices(queries.data(), kBatch, hits.data(), found.get());
    });
    backend.flushUtility();
    backend.flushUtility();  // nothing twice
    for (uint32_t s : c.cache.liveSlots()) {
        const double gained = double(c.cache.utility(s)) - before[s];
        ASSERT_NEAR(gained, expected[s], 1e-4 * (1.0 + expected[s])) << "record " << s;
    }
    // The lookups counted themselves on their threads too (render --stats: lookup_ns).
    const LookupStats stats = backend.lookupStats();
    EXPECT_EQ(stats.extensions, uint64_t(kBatches) * kBatch);
    EXPECT_EQ(stats.extensionsExact, exactAnswers);
    EXPECT_GT(stats.extensionSeconds, 0.0);
    // Bounce 1 (every third query) is the checked one, timed apart as well.
    EXPECT_EQ(stats.checkedExtensions, uint64_t(kBatches) * ((kBatch + 2) / 3));
    EXPECT_GT(stats.checkedSeconds, 0.0);
    EXPECT_LT(stats.checkedSeconds, stats.extensionSeconds);
    EXPECT_EQ(stats.lightSamples, 0u);
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

/// Share of the cache's utility held by records on the red-wall side of the built-in box.
float redSideShare(const VisibilityCache& cache) {
    float red = 0.0f, total = 0.0f;
    for (uint32_t s : cache.liveSlots()) {
        total += cache.utility(s);
        if (cache.record(s).p.x > 0.278f) red += cache.utility(s);
    }
    return total > 0.0f ? red / total : 0.5f;
}

// SPEC 5: utility follows what the renderer uses, so when the camera turns from the red wall
// to the green one, the records on the green side become the useful ones.
TEST(CachePath, MovedCameraShiftsUtilityToTheNewlySeenRegion) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    CacheConfig config;
    config.capacity = 300;
    config.mapResolution = 32;
    VisibilityCache cache(config);
    CacheRefiner(accel, cache, 9).build(PerspectiveCamera(scene.camera, 32, 32));

    auto view = [&](Vec3 target) {
        CameraDesc d;
        d.cameraToWorld =
            Transform::lookAt(Vec3(0.278f, 0.27f, 0.25f), target, Vec3(0, 1, 0)).inverse();
        d.fovDegrees = 40.0f;
        return PerspectiveCamera(d, 24, 24);
    };
    PerspectiveCamera camera = view(Vec3(0.556f, 0.27f, 0.3f));  // the red wall
    CachePathSettings settings;
    settings.backend.fromBounce = 1;
    settings.refineSteps = 1;  // keeps the per-pass decay of utility running
    CachePathTracer tracer(accel, camera, cache, settings, 1);
    test::renderPasses(tracer, 24, 24, 8, 1);
    float before = redSideShare(cache);
    camera = view(Vec3(0.0f, 0.27f, 0.3f));  // the green wall
    test::renderPasses(tracer, 24, 24, 16, 2);
    float after = redSideShare(cache);
    EXPECT_GT(before, 0.6f);
    EXPECT_LT(after, 0.4f) << "before " << before;
}

// Paths traced as a batch (the renderer's tiles) draw the same random numbers and ask the
// same questions as paths traced one at a time, so every sample must be identical: the batch
// only reorders the cache's memory reads.
TEST(CachePath, BatchedPathsGiveTheSameSamplesAsSinglePaths) {
    CornellWithCache c;
    for (int fromBounce : {1, 2}) {
        CacheBackendSettings settings;
        settings.fromBounce = fromBounce;
        CacheBackend backend(c.accel, c.cache, *c.grid, settings);
        PathTracerSettings s;
        s.maxDepth = 5;
        PathTracer pt(c.accel, c.camera, s, &backend);
        constexpr size_t kCount = 256;
        std::vector<Vec2> raster(kCount);
        std::vector<Rng> batchRngs, singleRngs;
        for (size_t i = 0; i < kCount; ++i) {
            raster[i] = Vec2(float(i % 32) + 0.5f, float(i / 32 * 4) + 0.5f);
            batchRngs.emplace_back(hashSeed(7, i));
            singleRngs.emplace_back(hashSeed(7, i));
        }
        std::vector<Color> batch(kCount);
        pt.sampleBatch(raster.data(), kCount, batchRngs.data(), batch.data());
        int nonBlack = 0;
        for (size_t i = 0; i < kCount; ++i) {
            Color single = pt.samplePixel(raster[i].x, raster[i].y, singleRngs[i]);
            EXPECT_EQ(single.r, batch[i].r) << "sample " << i << " from bounce " << fromBounce;
            EXPECT_EQ(single.g, batch[i].g) << "sample " << i;
            EXPECT_EQ(single.b, batch[i].b) << "sample " << i;
            nonBlack += !single.isBlack();
        }
        EXPECT_GT(nonBlack, int(kCount) / 2);  // the comparison saw real light
    }
}

// SPEC 7 and CachedShadows: by default the light samples of a checked snap's vertices (the
// first cached bounce) are exact shadow rays, the deeper, unchecked vertices' ask the cache;
// `on` sends both to the cache, and with the paper's snap everywhere nothing is checked.
TEST(CachePath, UncheckedCachedShadowsLeaveCheckedVerticesToExactRays) {
    CornellWithCache c;
    // Light samples from the camera's hits towards the box's light, as bounce 1 and 2 vertices.
    std::vector<ShadowQuery> queries;
    Rng rng(7);
    for (int y = 0; y < c.camera.height(); y += 2)
        for (int x = 0; x < c.camera.width(); x += 2) {
            SurfaceHit hit;
            if (!c.accel.intersect(c.camera.generateRay(x + 0.5f, y + 0.5f), &hit)) continue;
            auto ls = c.scene.lights[0]->sampleLi(hit.p, rng.next2D());
            if (!ls || !(dot(ls->wi, hit.ng) > 0)) continue;
            for (int bounce : {1, 2})
                queries.push_back({hit.p, hit.ng, ls->wi, bounce, ls->distance,
                                   rng.independentFloat(), 0});
        }
    ASSERT_GT(queries.size(), 200u);
    const ExactVisibility exact(c.accel);
    std::vector<float> truth(queries.size());
    exact.lightVisibilities(queries.data(), queries.size(), truth.data());
    // The light samples each setting asks of the cache, and whether bounce 1's answers are
    // the exact rays'.
    auto run = [&](CachedShadows shadows, LookupMode lookup, uint64_t* asked, bool* firstExact) {
        CacheBackendSettings settings;
        settings.fromBounce = 1;
        settings.lookup = lookup;
        settings.shadows = shadows;
        CacheBackend backend(c.accel, c.cache, *c.grid, settings);
        std::vector<float> v(queries.size());
        backend.lightVisibilities(queries.data(), queries.size(), v.data());
        *asked = backend.lookupStats().lightSamples;
        *firstExact = true;
        for (size_t i = 0; i < queries.size(); ++i)
            if (queries[i].bounce == 1 && v[i] != truth[i]) *firstExact = false;
    };
    const uint64_t perBounce = queries.size() / 2;
    uint64_t asked;
    bool firstExact;
    run(CachedShadows::kUnchecked, LookupMode::kSnap, &asked, &firstExact);
    EXPECT_EQ(asked, perBounce);  // bounce 2 only
    EXPECT_TRUE(firstExact);
    run(CachedShadows::kAll, LookupMode::kSnap, &asked, &firstExact);
    EXPECT_EQ(asked, 2 * perBounce);
    EXPECT_FALSE(firstExact) << "the cache's answers should differ somewhere from exact rays";
    run(CachedShadows::kUnchecked, LookupMode::kSnapPaper, &asked, &firstExact);
    EXPECT_EQ(asked, 2 * perBounce);
    run(CachedShadows::kNone, LookupMode::kSnap, &asked, &firstExact);
    EXPECT_EQ(asked, 0u);
    EXPECT_TRUE(firstExact);
}

// CacheBackendSettings::gapScale: a vertex on its true surface that a segment shorter than
// the gap (gapScale times the records' spacing) reached (between a mattress and its sheet,
// say) extends and tests its light samples with exact rays; the same vertex reached from
// afar asks the cache. Vertices
// that a paper snap placed are marked approximate (their arrival says nothing of a gap);
// a checked snap's are not.
TEST(CachePath, VerticesInNarrowGapsAreLeftToExactRays) {
    CornellWithCache c;
    const float spacing = c.cache.scale();
    ASSERT_GT(spacing, 0.0f);
    std::vector<ExtensionQuery> extensions;
    std::vector<ShadowQuery> shadows;
    Rng rng(12);
    for (int y = 0; y < c.camera.height(); ++y)
        for (int x = 0; x < c.camera.width(); ++x) {
            SurfaceHit hit;
            if (!c.accel.intersect(c.camera.generateRay(x + 0.5f, y + 0.5f), &hit)) continue;
            const Vec3 ng = faceForward(hit.ng, -c.camera.generateRay(x + 0.5f, y + 0.5f).dir);
            const Vec3 dir = Frame::fromNormal(ng).toWorld(sampleCosineHemisphere(rng.next2D()));
            extensions.push_back({hit.p, ng, dir, 1, false, rng.independentFloat()});
            auto ls = c.scene.lights[0]->sampleLi(hit.p, rng.next2D());
            if (ls && dot(ls->wi, ng) > 0)
                shadows.push_back({hit.p, ng, ls->wi, 1, ls->distance, rng.independentFloat(), 0});
        }
    ASSERT_GT(extensions.size(), 500u);
    ASSERT_GT(shadows.size(), 200u);
    const ExactVisibility exact(c.accel);
    std::vector<SurfaceHit> truth(extensions.size());
    std::unique_ptr<bool[]> truthFound(new bool[extensions.size()]);
    exact.nextVertices(extensions.data(), extensions.size(), truth.data(), truthFound.get());
    std::vector<float> truthVisible(shadows.size());
    exact.lightVisibilities(shadows.data(), shadows.size(), truthVisible.data());

    const float gap = CacheBackendSettings{}.gapScale * spacing;
    for (const float arrival : {0.5f * gap, 2.0f * gap}) {
        const bool inGap = arrival < gap;
        for (ExtensionQuery& q : extensions) q.arrival = arrival;
        for (ShadowQuery& q : shadows) q.arrival = arrival;
        CacheBackendSettings settings;
        settings.fromBounce = 1;
        settings.shadows = CachedShadows::kAll;
        CacheBackend backend(c.accel, c.cache, *c.grid, settings);
        std::vector<SurfaceHit> hits(extensions.size());
        std::unique_ptr<bool[]> found(new bool[extensions.size()]);
        backend.nextVertices(extensions.data(), extensions.size(), hits.data(), found.get());
        std::vector<float> visible(shadows.size());
        backend.lightVisibilities(shadows.data(), shadows.size(), visible.data());
        const LookupStats stats = backend.lookupStats();
        EXPECT_EQ(stats.extensions, inGap ? 0u : extensions.size()) << "arrival " << arrival;
        EXPECT_EQ(stats.lightSamples, inGap ? 0u : shadows.size()) << "arrival " << arrival;
        if (!inGap) continue;
        for (size_t i = 0; i < extensions.size(); ++i) {
            ASSERT_EQ(found[i], truthFound[i]) << i;
            if (found[i]) {
                EXPECT_EQ(hits[i].p, truth[i].p) << i;
            }
        }
        for (size_t i = 0; i < shadows.size(); ++i) EXPECT_EQ(visible[i], truthVisible[i]) << i;
    }

    // Bounce 1 checked, bounce 2 the paper's snap: only the second kind is approximate.
    for (ExtensionQuery& q : extensions) q.arrival = kInfinity;
    CacheBackendSettings settings;
    settings.fromBounce = 1;
    CacheBackend backend(c.accel, c.cache, *c.grid, settings);
    for (const int bounce : {1, 2}) {
        for (ExtensionQuery& q : extensions) q.bounce = bounce;
        std::vector<SurfaceHit> hits(extensions.size());
        std::unique_ptr<bool[]> found(new bool[extensions.size()]);
        backend.nextVertices(extensions.data(), extensions.size(), hits.data(), found.get());
        size_t approximate = 0, answered = 0;
        for (size_t i = 0; i < extensions.size(); ++i) {
            answered += found[i];
            approximate += found[i] && hits[i].approximate;
        }
        if (bounce == 1) {
            EXPECT_EQ(approximate, 0u);
        } else {
            EXPECT_GT(approximate, answered / 2);
        }
    }
}

}  // namespace
}  // namespace viscache
