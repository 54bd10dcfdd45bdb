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

namespace {

Vec3 pointAt(const float* xyz, size_t i) { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }
Vec3 normalAt(const float* xyz, size_t i) { return xyz ? pointAt(xyz, i) : Vec3(); }

}  // namespace

Cache::Cache(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Cache::Cache(Cache&&) noexcept = default;
Cache& Cache::operator=(Cache&&) noexcept = default;
Cache::~Cache() = default;

Cache Cache::build(const Scene& scene, const CacheOptions& options) {
    // The command line's checks (cache_options.cpp), as errors naming the value.
    if (options.records < 1 || options.records > 10000000)
        throw Error(fmt::format("records {}: expected 1 to 10000000", options.records));
    if (options.mapResolution < 8 || options.mapResolution > 1024)
        throw Error(fmt::format("map resolution {}: expected 8 to 1024", options.mapResolution));
    if (!(options.alpha >= 0.0f && options.alpha <= 1.0f))
        throw Error(fmt::format("alpha {}: expected 0 to 1", options.alpha));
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
