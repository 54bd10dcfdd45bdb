// `viscache cache build|inspect|visualize`: a visibility cache built once, saved to a file
// (SPEC 6 "save and load"), examined, and drawn as the paper's Figure 4 (importance).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "cache_options.h"
#include "commands.h"
#include "interrupt.h"
#include "json_report.h"
#include "viscache/cache/refinement_loop.h"
#include "scene_options.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/importance.h"
#include "viscache/cache/neighbours.h"
#include "viscache/cache/persistence.h"
#include "viscache/cache/refinement.h"
#include "viscache/render/film.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

namespace viscache::cli {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

struct CacheBuildOptions {
    std::string scene;
    std::string out;
    int steps = 0;
    uint64_t seed = 1;
    CacheOptions cache;
    CommonOptions common;
};

struct CacheInspectOptions {
    std::string file;
    bool json = false;
};

struct CacheVisualizeOptions {
    std::string scene;
    std::string cache;
    std::string out;
    std::string res;
    CommonOptions common;
};

int runCacheBuild(const CacheBuildOptions& o) {
    const std::atomic<bool>& stop = installInterruptHandlers();
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    const Scene& scene = setup->scene;
    const EmbreeScene& accel = *setup->accel;
    const PerspectiveCamera& camera = *setup->camera;
    const double loadSeconds = setup->loadSeconds + setup->buildSeconds;

    const auto t1 = Clock::now();
    VisibilityCache cache(cacheConfig(o.cache));
    CacheRefiner refiner(accel, cache, o.seed);
    refiner.build(camera);
    const double buildSeconds = secondsSince(t1);
    info("built {} records (capacity {}, maps {}x{}) in {:.2f} s", cache.size(), cache.capacity(),
         cache.config().mapResolution, cache.config().mapResolution, buildSeconds);

    // A signal ends the refinement early; the cache refined so far is still saved.
    RefineLoopResult loop =
        runRefinementLoop(accel, camera, cache, refiner, o.steps, o.seed, "refine", &stop);
    // Saved gamma is that of the final cache, not of the last step's start.
    updateImportance(cache);

    const auto t2 = Clock::now();
    saveCache(cache, scene, o.out);
    const double saveSeconds = secondsSince(t2);
    std::error_code ec;
    const uintmax_t fileBytes = std::filesystem::file_size(o.out, ec);
    info("wrote {}: {} records, {} bytes ({} in memory); scene {:.2f} s, build {:.2f} s, "
         "{} refinement steps {:.2f} s ({} without a placement), save {:.2f} s",
         o.out, cache.size(), ec ? 0 : fileBytes, cache.bytes(), loadSeconds, buildSeconds,
         loop.steps, loop.seconds, loop.failedPlacements, saveSeconds);
    if (stop.load()) {
        info("interrupted after {} of {} refinement steps; the cache so far was saved",
             loop.steps, o.steps);
        return interruptedExitCode();
    }
    return 0;
}

/// min, mean, max and variance of one statistic over the records.
nlohmann::json statistics(const std::vector<float>& v) {
    if (v.empty()) return {{"min", 0.0}, {"mean", 0.0}, {"max", 0.0}, {"variance", 0.0}};
    double sum = 0.0, lo = v[0], hi = v[0];
    for (float x : v) {
        sum += x;
        lo = std::min(lo, double(x));
        hi = std::max(hi, double(x));
    }
    const double mean = sum / double(v.size());
    double sq = 0.0;  // two passes: the variance of values near 1 loses nothing to cancellation
    for (float x : v) sq += (x - mean) * (x - mean);
    return {{"min", lo}, {"mean", mean}, {"max", hi}, {"variance", sq / double(v.size())}};
}

int runCacheInspect(const CacheInspectOptions& o) {
    const CacheFileSummary s = readCacheSummary(o.file);
    const nlohmann::json rho = statistics(s.rho), gamma = statistics(s.gamma),
                         utility = statistics(s.utility);
    if (o.json) {
        nlohmann::json j = {
            {"file", o.file},
            {"format_version", s.version},
            {"scene_fingerprint", fmt::format("{:016x}", s.sceneFingerprint)},
            {"records", s.records()},
            {"capacity", s.config.capacity},
            {"map_resolution", s.config.mapResolution},
            {"alpha", s.config.alpha},
            {"correlation_directions", s.config.correlationDirections},
            {"neighbour_candidates", s.config.neighbourCandidates},
            {"scale", s.scale},
            {"file_bytes", s.fileBytes},
            {"memory_bytes", s.memoryBytes},
            {"rho", rho},
            {"gamma", gamma},
            {"utility", utility},
        };
        writeJsonReport(j, "");
        return 0;
    }
    auto line = [](const char* name, const nlohmann::json& st) {
        fmt::print("{:<9} min {:.4f}  mean {:.4f}  max {:.4f}  variance {:.6f}\n", name,
                   st["min"].get<double>(), st["mean"].get<double>(), st["max"].get<double>(),
                   st["variance"].get<double>());
    };
    fmt::print("{}: viscache cache, format version {}, scene fingerprint {:016x}\n", o.file,
               s.version, s.sceneFingerprint);
    fmt::print("records   {} of capacity {}, maps {}x{}\n", s.records(), s.config.capacity,
               s.config.mapResolution, s.config.mapResolution);
    fmt::print("bytes     {} in the file, {} in memory when loaded\n", s.fileBytes, s.memoryBytes);
    fmt::print("config    alpha {}, {} correlation directions, {} neighbour candidates, scale {}\n",
               s.config.alpha, s.config.correlationDirections, s.config.neighbourCandidates,
               s.scale);
    line("rho", rho);
    line("gamma", gamma);
    line("utility", utility);
    return 0;
}

/// Blue (0) through cyan, green and yellow to red (1), in linear RGB.
Color importanceRamp(float t) {
    static const Color kStops[] = {Color(0.02f, 0.05f, 0.8f), Color(0.0f, 0.6f, 0.8f),
                                   Color(0.05f, 0.7f, 0.05f), Color(0.9f, 0.8f, 0.0f),
                                   Color(0.85f, 0.02f, 0.01f)};
    constexpr int kSegments = 4;
    float x = std::clamp(t, 0.0f, 1.0f) * kSegments;
    int i = std::min(int(x), kSegments - 1);
    float f = x - float(i);
    return kStops[i] * (1.0f - f) + kStops[i + 1] * f;
}

int runCacheVisualize(const CacheVisualizeOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common, o.res);
    const Scene& scene = setup->scene;
    const EmbreeScene& accel = *setup->accel;
    const PerspectiveCamera& camera = *setup->camera;
    const int width = camera.width(), height = camera.height();
    std::unique_ptr<VisibilityCache> cache = loadCache(o.cache, scene);
    if (cache->size() == 0) throw Error(o.cache + ": the cache holds no records to visualise");

    // Gamma as refinement would see it now (the saved value is as of the last step).
    updateImportance(*cache);
    float lo = kInfinity, hi = -kInfinity;
    const std::vector<uint32_t> slots = cache->liveSlots();
    for (uint32_t s : slots) {
        lo = std::min(lo, cache->record(s).gamma);
        hi = std::max(hi, cache->record(s).gamma);
    }
    const float range = hi > lo ? hi - lo : 1.0f;

    Image image;
    image.width = width;
    image.height = height;
    image.pixels.assign(size_t(width) * height, Color(0.05f, 0.05f, 0.05f));
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            Ray ray = camera.generateRay(float(x) + 0.5f, float(y) + 0.5f);
            SurfaceHit hit;
            if (!accel.intersect(ray, &hit)) continue;
            const Vec3 n = faceForward(hit.ng, -ray.dir);
            // The record a cached lookup would trust most here (paper Figure 4); where none
            // has w > 0 (facing away, say), the spatially nearest one still shows its region.
            uint32_t slot = kInvalidId;
            float w = 0.0f;
            if (weightedNearest(*cache, hit.p, n, 1, &slot, &w) == 0)
                cache->nearest(hit.p, 1, &slot);
            const float t = (cache->record(slot).gamma - lo) / range;
            // Lightly shaded by the view angle so the geometry stays readable.
            const float shade = 0.4f + 0.6f * std::abs(dot(n, ray.dir));
            image.at(x, y) = importanceRamp(t) * shade;
        }
    });

    // Records the camera sees, as small black dots.
    const int radius = std::max(1, std::min(width, height) / 240);
    const Vec3 eye = camera.position();
    size_t drawn = 0;
    for (uint32_t s : slots) {
        const Record& r = cache->record(s);
        float px, py;
        if (!camera.project(r.p, &px, &py) || px < 0 || py < 0 || px >= float(width) ||
            py >= float(height))
            continue;
        // Lifted off its surface towards the camera, so its own surface does not hide it
        // (and a record facing away lies behind it, hidden as it should be).
        const Vec3 target = accel.offsetOrigin(r.p, r.n, eye - r.p);
        const Vec3 d = target - eye;
        const float len = length(d);
        if (len <= 0.0f || accel.occluded(Ray{eye, d / len, 0.0f, len * (1.0f - 1e-4f)})) continue;
        ++drawn;
        const int cx = int(px), cy = int(py);
        for (int y = std::max(0, cy - radius); y <= std::min(height - 1, cy + radius); ++y)
            for (int x = std::max(0, cx - radius); x <= std::min(width - 1, cx + radius); ++x)
                if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius * radius)
                    image.at(x, y) = Color(0.0f, 0.0f, 0.0f);
    }
    writeImage(image, o.out);
    info("wrote {}: {} records ({} visible), gamma from {:.4f} (blue) to {:.4f} (red)", o.out,
         cache->size(), drawn, lo, hi);
    return 0;
}

}  // namespace

void addCacheCommand(CLI::App& app, int& exitCode) {
    CLI::App* group = app.add_subcommand("cache", "Build, inspect and visualise saved visibility caches");
    group->require_subcommand(1);

    auto b = std::make_shared<CacheBuildOptions>();
    CLI::App* build = group->add_subcommand(
        "build", "Build a cache from the scene camera, refine it and save it to a file");
    build->add_option("scene", b->scene, "Scene file (default: the built-in Cornell box)");
    build->add_option("--out,-o", b->out, "Cache file to write (e.g. scene.vcache)")->required();
    build->add_option("--steps", b->steps, "Refinement steps after the initial build")
        ->check(CLI::Range(0, 10000000))
        ->capture_default_str();
    build->add_option("--seed", b->seed, "Seed")->capture_default_str();
    addCacheOptions(*build, b->cache);
    addCommonOptions(*build, b->common);
    build->callback([b, &exitCode] { exitCode = runCacheBuild(*b); });

    auto i = std::make_shared<CacheInspectOptions>();
    CLI::App* inspect = group->add_subcommand(
        "inspect", "Print a cache file's size, configuration and record statistics (no scene needed)");
    inspect->add_option("file", i->file, "Cache file")->required();
    inspect->add_flag("--json", i->json, "Print a JSON report instead of text");
    inspect->callback([i, &exitCode] { exitCode = runCacheInspect(*i); });

    auto v = std::make_shared<CacheVisualizeOptions>();
    CLI::App* vis = group->add_subcommand(
        "visualize", "Draw each pixel in the importance of the record that covers it (paper Figure 4)");
    vis->add_option("scene", v->scene, "Scene file the cache was built for (default: the built-in Cornell box)");
    vis->add_option("--cache", v->cache, "Cache file")->required();
    vis->add_option("--out,-o", v->out, "Image to write (.png)")->required();
    vis->add_option("--res", v->res, "Image resolution WIDTHxHEIGHT (default: the scene's)");
    addCommonOptions(*vis, v->common);
    vis->callback([v, &exitCode] { exitCode = runCacheVisualize(*v); });
}

}  // namespace viscache::cli
