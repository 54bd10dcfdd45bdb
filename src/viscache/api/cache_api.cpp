// The API's Cache: build, refine, save, load and pairwise visibility queries.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "viscache/api/handles.h"
#include "viscache/cache/persistence.h"
#include "viscache/cache/query.h"
#include "viscache/cache/refinement_loop.h"
#include "viscache/util/error.h"
#include "viscache/util/rng.h"

namespace viscache::api {

Cache::Cache(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Cache::Cache(Cache&&) noexcept = default;
Cache& Cache::operator=(Cache&&) noexcept = default;
Cache::~Cache() = default;

Cache Cache::build(const Scene& scene, const CacheOptions& options) {
    // The cache refuses a capacity of 0, a map resolution out of range, an alpha outside
    // [0, 1] and a size past physical memory.
    CacheConfig config;
    config.capacity = options.records;
    config.mapResolution = options.mapResolution;
    config.alpha = options.alpha;
    auto impl = std::make_unique<Impl>();
    impl->scene = scene.shared();
    impl->seed = options.seed;
    impl->cache = std::make_unique<VisibilityCache>(config);
    impl->refiner = std::make_unique<CacheRefiner>(*impl->scene->accel, *impl->cache, options.seed);
    impl->refiner->build(*impl->scene->camera);
    return Cache(std::move(impl));
}

Cache Cache::load(const std::string& path, const Scene& scene) {
    auto impl = std::make_unique<Impl>();
    impl->scene = scene.shared();
    impl->cache = loadCache(path, impl->scene->scene);
    return Cache(std::move(impl));
}

void Cache::refine(int steps) {
    if (steps < 0) throw Error(fmt::format("refine {}: expected 0 or more steps", steps));
    Impl& m = *m_impl;
    if (!m.refiner) {
        // A loaded cache: its links and correlations are recomputed once, as `cache refine` does.
        m.refiner = std::make_unique<CacheRefiner>(*m.scene->accel, *m.cache, m.seed);
        m.refiner->relinkAll();
    }
    runRefinementLoop(*m.scene->accel, *m.scene->camera, *m.cache, *m.refiner, steps,
                      hashSeed(m.seed, uint64_t(++m.refineCalls)));
}

void Cache::save(const std::string& path) const {
    saveCache(*m_impl->cache, m_impl->scene->scene, path);
}

size_t Cache::records() const { return m_impl->cache->size(); }
size_t Cache::bytes() const { return m_impl->cache->bytes(); }
int Cache::mapResolution() const { return m_impl->cache->config().mapResolution; }

void Cache::visibility(const float* a, const float* b, size_t count, float* out,
                       const float* aNormals, const float* bNormals) const {
    const VisibilityCache& cache = *m_impl->cache;
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        out[i] = cachedVisibilityBothEnds(cache, pointAt(a, i), normalAt(aNormals, i),
                                          pointAt(b, i), normalAt(bNormals, i))
                     .visibility;
    });
}

}  // namespace viscache::api
