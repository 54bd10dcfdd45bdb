#include "viscache/cache/refinement_loop.h"

#include <chrono>

#include "viscache/util/progress.h"
#include "viscache/util/rng.h"

namespace viscache {

RefineLoopResult runRefinementLoop(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                   VisibilityCache& cache, CacheRefiner& refiner, int steps,
                                   uint64_t seed, const char* label,
                                   const std::atomic<bool>* stop) {
    using Clock = std::chrono::steady_clock;
    auto secondsSince = [](Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    };
    RefineLoopResult result;
    result.timings.reserve(size_t(steps));
    result.gammaVariance.reserve(size_t(steps));
    ProgressBar progress(label, steps, 0, true);  // quiet output disables it
    const auto t0 = Clock::now();
    for (int s = 0; s < steps; ++s) {
        if (stop && stop->load()) break;
        if (s % kStepsPerFrame == 0) {
            const auto tu = Clock::now();
            cache.decayUtility(kUtilityDecay);
            gatherCameraUtility(accel, camera, cache, kUtilityPathsPerFrame, 1, 3,
                                hashSeed(seed, uint64_t(s)));
            result.utilitySeconds += secondsSince(tu);
        }
        StepResult r = refiner.step();
        if (!r.placed) ++result.failedPlacements;
        result.timings.push_back(r.timings);
        result.gammaVariance.push_back(r.importance.variance);
        result.steps = s + 1;
        const double elapsed = secondsSince(t0);
        progress.update(s + 1, elapsed, (s + 1) / elapsed, "steps");
    }
    progress.finish();
    result.seconds = secondsSince(t0);
    return result;
}

}  // namespace viscache
