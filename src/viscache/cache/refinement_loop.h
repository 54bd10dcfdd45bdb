#pragma once
// The refinement loop of `bench refine`, `cache build` and the library's Cache::refine: steps
// of CacheRefiner with utility gathered between them the way a renderer would between frames
// (SPEC 5).

#include <atomic>
#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/refinement.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// Utility is refreshed once per this many steps (a "frame").
inline constexpr int kStepsPerFrame = 10;
/// Camera paths that credit the records they would use, per frame.
inline constexpr int kUtilityPathsPerFrame = 4096;
/// Older utility is multiplied by this before each frame's paths are added.
inline constexpr float kUtilityDecay = 0.5f;

/// What runRefinementLoop measured.
struct RefineLoopResult {
    std::vector<StepTimings> timings;   ///< per step, by phase
    std::vector<double> gammaVariance;  ///< per step: variance of gamma before the step
    int steps = 0;                      ///< steps run (fewer than asked when stopped)
    int failedPlacements = 0;           ///< steps that found no place for a new record
    double utilitySeconds = 0;          ///< time spent gathering utility
    double seconds = 0;                 ///< wall time of the whole loop
};

/// Runs `steps` refinement steps of `refiner` on `cache`: every kStepsPerFrame steps,
/// utility decays by kUtilityDecay and kUtilityPathsPerFrame camera paths (bounces 1 to 3)
/// credit records. Deterministic for `seed`. Shows a progress bar labelled `label` unless
/// output is quiet. When `stop` (may be null) becomes true, the loop ends after the current step.
RefineLoopResult runRefinementLoop(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                   VisibilityCache& cache, CacheRefiner& refiner, int steps,
                                   uint64_t seed, const char* label = "refine",
                                   const std::atomic<bool>* stop = nullptr);

}  // namespace viscache
