// `viscache bench parameters`: the cache's two size parameters, the record count and the map
// resolution, against memory, build and refinement time, agreement with exact rays and snap
// speed and accuracy (the trade-off of the paper's section 5). One cache per combination, built
// fresh and measured as bench refine, bench visibility and bench throughput measure it.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cache_measurements.h"
#include "cache_options.h"
#include "commands.h"
#include "json_report.h"
#include "scene_options.h"
#include "viscache/util/log.h"
#include "viscache/util/memory.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct BenchParametersOptions {
    std::string scene;
    std::string json;
    std::vector<uint32_t> records = {1000, 2000, 4000, 8000, 16000};
    std::vector<int> mapResolutions = {64, 128, 256};
    int steps = 100;
    size_t pairs = 100000;
    size_t vertices = 262144;
    int repetitions = 3;
    uint64_t seed = 1;
    float alpha = CacheConfig{}.alpha;
    CommonOptions common;
};

/// What a cache may take: the machine's memory less what the process already holds (the
/// scene, its BVH) and this share of it, left for the system and the measurements' arrays.
constexpr double kMemoryHeadroom = 0.15;

/// All figures of one fresh cache; the measurements run in the order that leaves each one the
/// cache as built (refinement, which moves records, comes last).
nlohmann::json measureCombination(const SceneSetup& setup, const BenchParametersOptions& o,
                                  const CacheConfig& config) {
    BuiltCache built = buildCacheTimed(*setup.accel, *setup.camera, config, o.seed);
    const nlohmann::json visibility =
        measureVisibility(*setup.accel, *setup.camera, *built.cache, o.pairs, o.seed);
    const nlohmann::json throughput = measureThroughput(*setup.accel, *setup.camera, *built.cache,
                                                        o.vertices, o.repetitions, o.seed);
    const nlohmann::json refinement =
        measureRefinement(*setup.accel, *setup.camera, built, o.steps, o.seed);
    nlohmann::json run = {
        {"records", config.capacity},
        {"map_res", config.mapResolution},
        {"records_built", built.cache->size()},
        {"bytes", built.cache->bytes()},
        {"bytes_per_record", VisibilityCache::bytesPerRecord(config.mapResolution)},
        {"build_s", built.buildSeconds},
        {"step_ms_median", refinement["step_ms_median"]},
        {"step_ms_p95", refinement["step_ms_p95"]},
        {"agreement_both_ends", visibility["both_ends"]["agreement"]},
        {"agreement_one_end", visibility["one_end"]["agreement"]},
        {"uncovered_both_ends", visibility["both_ends"]["uncovered"]},
    };
    for (const char* key :
         {"cache_snap_mrays_s", "snap_within_5_percent_of_exact", "snap_bvh_fallback_fraction",
          "cache_snap_paper_mrays_s", "snap_paper_within_5_percent_of_exact", "embree_mrays_s",
          "ratio_snap", "ratio_snap_paper", "light_sample_agreement"})
        run[key] = throughput.at(key);
    run["build_phases_s"] = buildJson(built)["build_phases_s"];
    return run;
}

int runBenchParameters(const BenchParametersOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    const double limit =
        (1.0 - kMemoryHeadroom) * double(physicalMemoryBytes()) - double(residentBytes());
    nlohmann::json runs = nlohmann::json::array();
    const size_t total = o.records.size() * o.mapResolutions.size();
    size_t done = 0;
    for (int res : o.mapResolutions) {
        for (uint32_t records : o.records) {
            ++done;
            CacheConfig config;
            config.capacity = records;
            config.mapResolution = res;
            config.alpha = o.alpha;
            const double need = double(records) * double(VisibilityCache::bytesPerRecord(res));
            if (need > limit) {
                // Reported, not fatal: the other combinations still tell their story.
                runs.push_back({{"records", records},
                                {"map_res", res},
                                {"skipped", fmt::format("needs {}, more than the {} this "
                                                        "machine has left for it",
                                                        formatBytes(need), formatBytes(limit))}});
                warn("bench parameters: {} records at map resolution {} skipped: it needs {}",
                     records, res, formatBytes(need));
                continue;
            }
            info("bench parameters: {} records at map resolution {} ({} of {})", records, res, done,
                 total);
            runs.push_back(measureCombination(*setup, o, config));
        }
    }
    nlohmann::json j = {
        {"bench", "parameters"},
        {"scene", setup->scene.source},
        {"triangles", setup->scene.triangleCount()},
        {"subdivide", o.common.subdivide},
        {"threads", workerThreads()},
        {"alpha", o.alpha},
        {"steps", o.steps},
        {"pairs", o.pairs},
        {"vertices", o.vertices},
        {"runs", runs},
    };
    writeJsonReport(j, o.json);
    return 0;
}

}  // namespace

void addBenchParametersCommand(CLI::App& bench, int& exitCode) {
    auto o = std::make_shared<BenchParametersOptions>();
    CLI::App* cmd = bench.add_subcommand(
        "parameters",
        "Memory, build, refinement, agreement and snaps per record count and map "
        "resolution");
    cmd->add_option("scene", o->scene, "Scene file (default: the built-in Cornell box)");
    cmd->add_option("--json", o->json, "Write the report here (default: standard output)");
    cmd->add_option("--records", o->records, "Comma-separated record counts")
        ->delimiter(',')
        ->check(CLI::Range(1u, kMaxRecordsOption))
        ->capture_default_str();
    cmd->add_option("--map-res", o->mapResolutions, "Comma-separated map resolutions R (R x R)")
        ->delimiter(',')
        ->check(CLI::Range(kMinMapResolutionOption, kMaxMapResolutionOption))
        ->capture_default_str();
    cmd->add_option("--steps", o->steps, "Refinement steps timed per cache")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    cmd->add_option("--pairs", o->pairs, "Surface point pairs for the agreement")
        ->check(CLI::Range(size_t(1), size_t(100000000)))
        ->capture_default_str();
    cmd->add_option("--vertices", o->vertices, "Path vertices for the snap throughput")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
    cmd->add_option("--repetitions", o->repetitions, "Timed repetitions of each snap run")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--alpha", o->alpha, "Importance weight of correlation against utility")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Seed");
    addCommonOptions(*cmd, o->common);
    cmd->callback([o, &exitCode] { exitCode = runBenchParameters(*o); });
}

}  // namespace viscache::cli
