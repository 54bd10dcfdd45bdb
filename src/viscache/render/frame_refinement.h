#pragma once
// What every renderer that refines the visibility cache between frames does (paper 3.3 and
// 4): a few refinement steps with the utility the last frame credited, the record grid kept
// current around what moved, then older utility fades (SPEC 5). Shared by `cache-path` and
// `ir`.

#include <chrono>
#include <cstdint>

#include "viscache/cache/record_grid.h"
#include "viscache/cache/refinement.h"

namespace viscache {

/// Refinement between frames of one cache, with the candidate grid its queries use.
class FrameRefinement {
public:
    /// Frames that refined between full rebuilds of the candidate grid (updated around moves
    /// otherwise).
    static constexpr int kGridRebuildInterval = 64;

    /// `accel` and `cache` must outlive this; `utilityDecay` multiplies utility after each
    /// frame's steps.
    FrameRefinement(const EmbreeScene& accel, VisibilityCache& cache, uint64_t seed,
                    float utilityDecay = 0.5f);

    /// Runs `steps` (>= 0) refinement steps before a frame, refreshes the grid around
    /// the records removed and added, now and then rebuilds it (the scale s drifts as
    /// records move), and decays utility. Returns the seconds it took.
    double refine(int steps);

    const RecordGrid& grid() const { return m_grid; }
    CacheRefiner& refiner() { return m_refiner; }
    /// Running estimate of one step's time in seconds (for time-share budgets).
    double stepSeconds() const { return m_stepSeconds; }
    /// Seconds spent in refine() so far.
    double seconds() const { return m_seconds; }
    /// Records placed by refine() so far (each step that placed one moved a record, or
    /// added one below capacity).
    uint64_t recordsMoved() const { return m_recordsMoved; }
    /// Gamma over the records before the last step (its variance is the paper's Figure 5);
    /// all zero before the first step.
    const ImportanceSummary& lastImportance() const { return m_lastImportance; }

private:
    VisibilityCache& m_cache;
    CacheRefiner m_refiner;
    RecordGrid m_grid;
    float m_utilityDecay;
    double m_stepSeconds = 2e-3;
    double m_seconds = 0;
    int m_refinedFrames = 0;
    uint64_t m_recordsMoved = 0;
    ImportanceSummary m_lastImportance;
};

}  // namespace viscache
