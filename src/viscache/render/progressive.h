#pragma once
// The progressive driver: passes of one sample per pixel over tiles in parallel (oneTBB),
// accumulated into a Film, until a sample count, a time limit or a stop request.

#include <atomic>
#include <cstdint>
#include <functional>

#include "viscache/render/film.h"
#include "viscache/render/integrator.h"
#include "viscache/scene/sampler.h"

namespace viscache {

/// When to stop and how to seed.
struct ProgressiveSettings {
    int maxPasses = 16;       ///< samples per pixel (0: no limit, then timeLimit must be set)
    /// Index of the first pass (its seeds, beginPass): a render continued in several calls
    /// (`compare` interleaves its methods pass by pass) numbers on from the passes it has.
    int firstPass = 0;
    double timeLimit = 0.0;   ///< seconds (0: none); a pass that would overrun it is not begun
    uint64_t seed = 0;        ///< the same seed gives the same image
    /// Each pixel's stream per pass (scene/sampler.h); independent random numbers unless set.
    SamplerDesc sampler = {SamplerType::kRandom, "random"};
    int tileSize = 16;        ///< square tiles handed to worker threads
    bool showProgress = true; ///< progress line on stderr (only drawn on a terminal)
    /// Called before each pass, before the integrator's beginPass (a moving camera restarts
    /// the film here). May be empty.
    std::function<void(int pass, Film& film)> beforePass;
};

/// What a render did.
struct RenderStats {
    int passes = 0;            ///< passes completed by this call = samples per pixel added
    double seconds = 0.0;      ///< wall time of the passes
    bool interrupted = false;  ///< stopped by a stop request (SIGINT/SIGTERM)
    uint64_t nonFinite = 0;    ///< samples discarded because they were NaN or infinite
};

/// Renders passes into `film` (adding to what it holds). `stop` may be null; when it becomes
/// true the driver finishes the current pass and returns.
RenderStats renderProgressive(Integrator& integrator, Film& film,
                              const ProgressiveSettings& settings,
                              const std::atomic<bool>* stop = nullptr);

}  // namespace viscache
