// Google Benchmark: Embree closest-hit throughput on the built-in Cornell box (always
// available) and, where the shared scenes exist, on bedroom.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "viscache/accel/embree_scene.h"
#include "viscache/analysis/ray_workload.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/util/simd.h"

namespace {

using namespace viscache;

void runIncoherent(benchmark::State& state, const Scene& scene) {
    EmbreeScene accel(scene);
    PerspectiveCamera camera(scene.camera, scene.width, scene.height);
    RayWorkload w = makeDiffuseSecondaryRays(accel, camera, 1 << 16, 7);
    size_t i = 0;
    for (auto _ : state) {
        SurfaceHit hit;
        benchmark::DoNotOptimize(accel.intersect(w.rays[i], &hit));
        i = (i + 1) % w.rays.size();
    }
    state.counters["Rays/s"] = benchmark::Counter(double(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}

void BM_IncoherentClosestHit_CornellBox(benchmark::State& state) {
    static Scene scene = makeCornellBox();
    runIncoherent(state, scene);
}
BENCHMARK(BM_IncoherentClosestHit_CornellBox);

void BM_IncoherentClosestHit_Bedroom(benchmark::State& state) {
    const char* env = std::getenv("VISCACHE_SCENES");
    std::filesystem::path dir = env ? env : "../shared/scenes";
    std::filesystem::path file = dir / "bedroom" / "scene.pbrt";
    if (!std::filesystem::exists(file)) {
        state.SkipWithError("bedroom scene not found (set VISCACHE_SCENES)");
        return;
    }
    LoadOptions options;
    options.ignoreMissing = true;
    static Scene scene = loadScene(file.string(), options);
    runIncoherent(state, scene);
}
BENCHMARK(BM_IncoherentClosestHit_Bedroom)->Unit(benchmark::kNanosecond);

}  // namespace

// Benchmark's own main, with the SIMD target the kernels dispatch to in the report's context.
int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("isa", viscache::simdTarget());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
