#include "viscache/render/cache_path_tracer.h"

#include <chrono>

namespace viscache {

CachePathTracer::CachePathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, const CachePathSettings& settings,
                                 uint64_t seed)
    : m_settings(settings), m_refinement(accel, cache, seed, settings.utilityDecay),
      m_backend(accel, cache, m_refinement.grid(), settings.backend),
      m_tracer(accel, camera, tracerSettings(settings), &m_backend) {}

PathTracerSettings CachePathTracer::tracerSettings(const CachePathSettings& settings) {
    PathTracerSettings path = settings.path;
    if (path.splitCount == 0) path.splitCount = kDefaultSplitCount;
    path.splitBounce = settings.backend.firstUncheckedBounce();
    return path;
}

void CachePathTracer::beginPass(int pass) {
    m_backend.flushUtility();  // refinement reads it (endPass normally did this already)
    if (pass > 0 && m_settings.refineSteps != 0) {
        const bool automatic = m_settings.refineSteps < 0;
        const int steps =
            automatic ? m_budget.stepsBeforePass(m_lastPassSeconds, m_refinement.stepSeconds())
                      : m_settings.refineSteps;
        const double seconds = m_refinement.refine(steps);
        // A pass without steps still decays utility; that is not refinement's time.
        if (automatic && steps > 0) m_budget.spend(seconds);
    }
    m_tracer.beginPass(pass);
    m_passStart = std::chrono::steady_clock::now();
}

void CachePathTracer::endPass(int pass) {
    m_tracer.endPass(pass);
    m_backend.flushUtility();
    m_lastPassSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_passStart).count();
}

}  // namespace viscache
