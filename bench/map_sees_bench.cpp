// Google Benchmark: mapSeesBatch, the lookup behind instant radiosity's cached and
// shadow-map visibility, on the built-in Cornell box: a record's map against batches of
// the camera's surface points (their positions and geometric normals), as a tile asks it.
#include <benchmark/benchmark.h>

#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/query.h"
#include "viscache/cache/refinement.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/default_scenes.h"

namespace {

using namespace viscache;

/// Camera hits of a 64 x 64 view as structure of arrays, in batches of kMaxBatch.
struct Targets {
    std::vector<float> x, y, z, nx, ny, nz;

    Targets(const EmbreeScene& accel, const PerspectiveCamera& camera, int size) {
        for (int py = 0; py < size; ++py)
            for (int px = 0; px < size; ++px) {
                Ray ray = camera.generateRay(float(px) + 0.5f, float(py) + 0.5f);
                SurfaceHit hit;
                if (!accel.intersect(ray, &hit)) continue;
                x.push_back(hit.p.x), y.push_back(hit.p.y), z.push_back(hit.p.z);
                nx.push_back(hit.ng.x), ny.push_back(hit.ng.y), nz.push_back(hit.ng.z);
            }
    }
    size_t batches() const { return x.size() / kMaxBatch; }
    TargetBatch batch(size_t b) const {
        const size_t o = b * kMaxBatch;
        return {&x[o], &y[o], &z[o], &nx[o], &ny[o], &nz[o], kMaxBatch};
    }
};

void BM_MapSeesBatch_CornellBox(benchmark::State& state) {
    static const Scene scene = makeCornellBox();
    static const EmbreeScene accel(scene);
    static const PerspectiveCamera camera(scene.camera, 64, 64);
    static VisibilityCache* cache = [] {
        CacheConfig config;
        config.capacity = 64;
        config.mapResolution = 128;
        auto* c = new VisibilityCache(config);
        CacheRefiner(accel, *c, 3).build(camera);
        return c;
    }();
    static const Targets targets(accel, camera, 64);
    const std::vector<uint32_t> live = cache->liveSlots();
    if (live.empty() || targets.batches() == 0) {
        state.SkipWithError("the Cornell box gave no records or fewer camera hits than a batch");
        return;
    }
    float out[kMaxBatch];
    size_t round = 0;
    for (auto _ : state) {
        const uint32_t slot = live[round % live.size()];
        const Record& r = cache->record(slot);
        mapSeesBatch(cache->layout(), cache->distanceMap(slot), r.p, r.frame,
                     targets.batch(round % targets.batches()), out);
        benchmark::DoNotOptimize(out);
        ++round;
    }
    state.counters["Targets/s"] = benchmark::Counter(double(state.iterations()) * kMaxBatch,
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MapSeesBatch_CornellBox);

}  // namespace
