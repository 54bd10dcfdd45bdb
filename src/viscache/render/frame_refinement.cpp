#include "viscache/render/frame_refinement.h"

namespace viscache {

FrameRefinement::FrameRefinement(const EmbreeScene& accel, VisibilityCache& cache, uint64_t seed,
                                 float utilityDecay)
    : m_cache(cache), m_refiner(accel, cache, seed), m_grid(cache), m_utilityDecay(utilityDecay) {}

double FrameRefinement::refine(int steps) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    if (steps > 0) {
        for (int s = 0; s < steps; ++s) {
            StepResult r = m_refiner.step();
            m_lastImportance = r.importance;
            if (r.added != kInvalidId) ++m_recordsMoved;
            // The grid copies record positions: refresh the cells around what moved.
            if (r.removed != kInvalidId) m_grid.updateAround(m_cache, r.removedAt);
            if (r.added != kInvalidId) m_grid.updateAround(m_cache, m_cache.record(r.added).p);
        }
        const double stepsDone = std::chrono::duration<double>(Clock::now() - t0).count();
        m_stepSeconds = 0.5 * m_stepSeconds + 0.5 * stepsDone / steps;
        if (++m_refinedFrames % kGridRebuildInterval == 0) m_grid = RecordGrid(m_cache);
    }
    // Refine with what the last frames credited, then let older statistics fade (SPEC 5),
    // every frame, whether it refined or not.
    m_cache.decayUtility(m_utilityDecay);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    m_seconds += seconds;
    return seconds;
}

}  // namespace viscache
