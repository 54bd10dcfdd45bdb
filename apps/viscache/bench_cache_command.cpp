// `viscache bench refine`, `bench visibility` and `bench throughput`: the visibility cache
// measured (cache_measurements.h), one figure set per command.
#include "cache_measurements.h"
#include "cache_options.h"
#include "commands.h"
#include "json_report.h"
#include "scene_options.h"
#include "viscache/util/log.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct BenchCacheOptions {
    std::string scene;
    std::string json;
    int steps = 500;
    size_t pairs = 100000;  ///< surface pairs (visibility) or path vertices (throughput)
    int repetitions = 5;
    uint64_t seed = 1;
    CacheOptions cache;
    CommonOptions common;
};

int runBenchRefine(const BenchCacheOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    CacheConfig config = cacheConfig(o.cache);
    // The build time includes allocating (and backing) the cache's storage.
    BuiltCache built = buildCacheTimed(*setup->accel, *setup->camera, config, o.seed);
    const VisibilityCache& cache = *built.cache;
    info("built {} records in {:.2f} s", cache.size(), built.buildSeconds);
    nlohmann::json j = {
        {"bench", "refine"},
        {"scene", setup->scene.source},
        {"records", cache.size()},
        {"capacity", cache.capacity()},
        {"map_resolution", config.mapResolution},
        {"alpha", config.alpha},
        {"threads", workerThreads()},
        {"bytes", cache.bytes()},
        {"bytes_per_record", VisibilityCache::bytesPerRecord(config.mapResolution)},
    };
    j.update(buildJson(built));
    j.update(measureRefinement(*setup->accel, *setup->camera, built, o.steps, o.seed));
    writeJsonReport(j, o.json);
    return 0;
}

int runBenchVisibility(const BenchCacheOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    CacheConfig config = cacheConfig(o.cache);
    BuiltCache built = buildCacheTimed(*setup->accel, *setup->camera, config, o.seed);
    nlohmann::json m =
        measureVisibility(*setup->accel, *setup->camera, *built.cache, o.pairs, o.seed);
    nlohmann::json j = {
        {"bench", "visibility"},
        {"scene", setup->scene.source},
        {"records", built.cache->size()},
        {"map_resolution", config.mapResolution},
    };
    // The both-ends figures also at the top level, where earlier reports had them.
    for (const char* key : {"agreement", "false_occluded", "false_visible", "uncovered"})
        j[key] = m["both_ends"][key];
    j.update(m);
    writeJsonReport(j, o.json);
    return 0;
}

int runBenchThroughput(const BenchCacheOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    CacheConfig config = cacheConfig(o.cache);
    BuiltCache built = buildCacheTimed(*setup->accel, *setup->camera, config, o.seed);
    nlohmann::json j = {
        {"bench", "throughput"},
        {"scene", setup->scene.source},
        {"triangles", setup->scene.triangleCount()},
        {"subdivide", o.common.subdivide},
        {"bvh_build_s", setup->buildSeconds},
        {"bvh_bytes", setup->accel->embreeBytes()},
        {"records", built.cache->size()},
        {"map_resolution", config.mapResolution},
    };
    j.update(measureThroughput(*setup->accel, *setup->camera, *built.cache, o.pairs,
                               o.repetitions, o.seed));
    writeJsonReport(j, o.json);
    return 0;
}

void addSceneAndCacheOptions(CLI::App& cmd, BenchCacheOptions& o) {
    cmd.add_option("scene", o.scene, "Scene file (default: the built-in Cornell box)");
    cmd.add_option("--json", o.json, "Write the report here (default: standard output)");
    cmd.add_option("--seed", o.seed, "Seed");
    addCacheOptions(cmd, o.cache);
    addCommonOptions(cmd, o.common);
}

}  // namespace

void addBenchCacheCommands(CLI::App& bench, int& exitCode) {
    auto r = std::make_shared<BenchCacheOptions>();
    CLI::App* refine = bench.add_subcommand(
        "refine", "Initial build and refinement steps of the visibility cache, timed by phase");
    addSceneAndCacheOptions(*refine, *r);
    refine->add_option("--steps", r->steps, "Refinement steps")
        ->check(CLI::Range(0, 10000000))
        ->capture_default_str();
    refine->callback([r, &exitCode] { exitCode = runBenchRefine(*r); });

    auto v = std::make_shared<BenchCacheOptions>();
    CLI::App* vis = bench.add_subcommand(
        "visibility", "Agreement of cached visibility with exact Embree rays on surface pairs");
    addSceneAndCacheOptions(*vis, *v);
    vis->add_option("--pairs", v->pairs, "Number of surface point pairs")
        ->check(CLI::Range(size_t(1), size_t(100000000)))
        ->capture_default_str();
    vis->callback([v, &exitCode] { exitCode = runBenchVisibility(*v); });

    auto t = std::make_shared<BenchCacheOptions>();
    t->pairs = 1 << 20;
    CLI::App* tp = bench.add_subcommand(
        "throughput", "Path extension by the cache (snap, march) against Embree rays, same work");
    addSceneAndCacheOptions(*tp, *t);
    tp->add_option("--vertices", t->pairs, "Path vertices (with their directions) in the workload")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
    tp->add_option("--repetitions", t->repetitions, "Timed repetitions (medians are reported)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    tp->callback([t, &exitCode] { exitCode = runBenchThroughput(*t); });
}

}  // namespace viscache::cli
