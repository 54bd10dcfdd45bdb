#include "viscache/render/cache_path_tracer.h"

#include <algorithm>
#include <chrono>

namespace viscache {

CachePathTracer::CachePathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, const CachePathSettings& settings,
                                 uint64_t seed)
    : m_cache(cache), m_settings(settings), m_refiner(accel, cache, seed), m_grid(cache),
      m_backend(accel, cache, m_grid, settings.backend),
      m_tracer(accel, camera, settings.path, &m_backend) {}

void CachePathTracer::beginPass(int pass) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const double passSeconds = std::chrono::duration<double>(t0 - m_passStart).count();
    if (pass > 0 && m_settings.refineSteps != 0) {
        int steps = m_settings.refineSteps;
        if (steps < 0)
            steps = std::clamp(int(kRefineShare * passSeconds / m_stepSeconds), 1, 256);
        // Refine with what the last passes credited, then let older statistics fade (SPEC 5).
        for (int s = 0; s < steps; ++s) {
            StepResult r = m_refiner.step();
            // The grid copies record positions: refresh the cells around what moved.
            if (r.removed != kInvalidId) m_grid.updateAround(m_cache, r.removedAt);
            if (r.added != kInvalidId) m_grid.updateAround(m_cache, m_cache.record(r.added).p);
        }
        const double stepsDone = std::chrono::duration<double>(Clock::now() - t0).count();
        m_stepSeconds = 0.5 * m_stepSeconds + 0.5 * stepsDone / steps;
        m_cache.decayUtility(m_settings.utilityDecay);
        // The scale s drifts as records move; a full rebuild now and then follows it.
        if (pass % kGridRebuildInterval == 0) m_grid = RecordGrid(m_cache);
        m_refineSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    m_passStart = Clock::now();
}

}  // namespace viscache
