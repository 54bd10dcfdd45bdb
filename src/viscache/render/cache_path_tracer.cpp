#include "viscache/render/cache_path_tracer.h"

#include <algorithm>
#include <chrono>

namespace viscache {

CachePathTracer::CachePathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, const CachePathSettings& settings,
                                 uint64_t seed)
    : m_settings(settings), m_refinement(accel, cache, seed, settings.utilityDecay),
      m_backend(accel, cache, m_refinement.grid(), settings.backend),
      m_tracer(accel, camera, settings.path, &m_backend) {}

void CachePathTracer::beginPass(int pass) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const double passSeconds = std::chrono::duration<double>(t0 - m_passStart).count();
    m_backend.flushUtility();  // refinement reads it (endPass normally did this already)
    if (pass > 0 && m_settings.refineSteps != 0) {
        int steps = m_settings.refineSteps;
        if (steps < 0)
            steps = std::clamp(int(kRefineShare * passSeconds / m_refinement.stepSeconds()), 1, 256);
        m_refinement.refine(pass, steps);
    }
    m_passStart = Clock::now();
}

void CachePathTracer::endPass(int pass) {
    (void)pass;
    m_backend.flushUtility();
}

}  // namespace viscache
