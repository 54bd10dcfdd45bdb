#include "viscache/render/cache_path_tracer.h"

#include <chrono>

namespace viscache {

CachePathTracer::CachePathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, const CachePathSettings& settings,
                                 uint64_t seed)
    : m_cache(cache), m_settings(settings), m_refiner(accel, cache, seed), m_grid(cache),
      m_backend(accel, cache, m_grid, settings.backend),
      m_tracer(accel, camera, settings.path, &m_backend) {}

void CachePathTracer::beginPass(int pass) {
    if (pass == 0 || m_settings.refineSteps <= 0) return;
    auto t0 = std::chrono::steady_clock::now();
    // Refine with what the last passes credited, then let older statistics fade (SPEC 5).
    for (int s = 0; s < m_settings.refineSteps; ++s) m_refiner.step();
    m_cache.decayUtility(m_settings.utilityDecay);
    m_grid = RecordGrid(m_cache);  // records moved: the grid copies their positions
    m_refineSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace viscache
