// `viscache bench ...`: measurements printed as JSON, baselines measured in the same run.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_report.h"
#include "scene_options.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/analysis/ray_workload.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct BenchRaysOptions {
    std::string scene;
    std::string json;
    size_t rays = 1 << 20;
    int repetitions = 7;
    uint64_t seed = 1;
    CommonOptions common;
};

int runBenchRays(const BenchRaysOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common);
    const Scene& scene = setup->scene;
    const EmbreeScene& accel = *setup->accel;
    const PerspectiveCamera& camera = *setup->camera;
    RayWorkload workload = makeDiffuseSecondaryRays(accel, camera, o.rays, o.seed);
    const size_t n = workload.rays.size();
    if (n == 0) throw Error("bench rays: no camera ray hits the scene");

    // The work an integrator does per secondary ray: closest hit plus the hit attributes
    // (position, normals, uv, material), so later cache lookups are compared like for like.
    std::vector<uint8_t> hitFlags(n);
    std::vector<double> seconds;
    uint64_t hits = 0;
    for (int rep = 0; rep < o.repetitions + 1; ++rep) {
        auto t0 = std::chrono::steady_clock::now();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const auto& r) {
            for (size_t i = r.begin(); i < r.end(); ++i) {
                SurfaceHit hit;
                hitFlags[i] = accel.intersect(workload.rays[i], &hit);
            }
        });
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (rep > 0) seconds.push_back(s);  // the first run warms caches and thread pools
        if (rep == 0) hits = uint64_t(std::count(hitFlags.begin(), hitFlags.end(), 1));
    }
    double med = median(seconds);
    nlohmann::json j = {
        {"bench", "rays"},
        {"scene", scene.source},
        {"triangles", scene.triangleCount()},
        {"rays", n},
        {"hit_fraction", double(hits) / double(n)},
        {"repetitions", o.repetitions},
        {"threads", workerThreads()},
        {"embree_mrays_s", double(n) / med * 1e-6},
        {"seconds_median", med},
        {"seconds", seconds},
        {"workload",
         "cosine-distributed secondary rays from camera-path vertices (bounces 1-3), "
         "closest hit with attributes"},
    };
    writeJsonReport(j, o.json);
    return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exitCode) {
    CLI::App* bench = app.add_subcommand("bench", "Measurements printed as JSON");
    bench->require_subcommand(1);

    auto o = std::make_shared<BenchRaysOptions>();
    CLI::App* rays = bench->add_subcommand(
        "rays", "Throughput of Embree closest-hit queries for incoherent diffuse secondary rays");
    rays->add_option("scene", o->scene, "Scene file (default: the built-in Cornell box)");
    rays->add_option("--json", o->json, "Write the report here (default: standard output)");
    rays->add_option("--rays", o->rays, "Number of rays in the workload")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
    rays->add_option("--repetitions", o->repetitions, "Timed repetitions (the median is reported)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    rays->add_option("--seed", o->seed, "Seed of the workload");
    addCommonOptions(*rays, o->common);
    rays->callback([o, &exitCode] { exitCode = runBenchRays(*o); });

    addBenchCacheCommands(*bench, exitCode);
    addBenchIrCommand(*bench, exitCode);
    addBenchScalingCommand(*bench, exitCode);
    addBenchParametersCommand(*bench, exitCode);
}

}  // namespace viscache::cli
