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
    /// Where set, each pass's index comes from here instead (negative: no more passes): the
    /// ranks of an MPI job take the next pass of one sequence from a shared counter, so a
    /// slower rank takes fewer, and their films add up to one process's. maxPasses then
    /// only bounds this call's passes (0: none).
    std::function<int()> nextPass;
    double timeLimit = 0.0;   ///< seconds (0: none); a pass that would overrun it is not begun
    uint64_t seed = 0;        ///< the same seed gives the same image
    /// Each pixel's stream per pass (scene/sampler.h); independent random numbers unless set.
    SamplerDesc sampler = {SamplerType::kRandom, "random"};
    int tileSize = 16;        ///< square tiles handed to worker threads
    bool showProgress = true; ///< progress line on stderr (only drawn on a terminal)
    /// Called before each pass, before the integrator's beginPass (a moving camera restarts
    /// the film here). May be empty.
    std::function<void(int pass, Film& film)> beforePass;
    /// A pass under way is given up when this (may be null) becomes true: its remaining
    /// tiles are skipped and the call returns with RenderStats::abandoned. The film then
    /// holds part of a pass and must be cleared before it is used again (`view` restarts
    /// when the camera moves, without waiting for the pass to end).
    const std::atomic<bool>* abandon = nullptr;
};

/// What a render did.
struct RenderStats {
    int passes = 0;            ///< passes completed by this call = samples per pixel added
    double seconds = 0.0;      ///< wall time of the passes
    bool interrupted = false;  ///< stopped by a stop request (SIGINT/SIGTERM)
    bool abandoned = false;    ///< a pass was given up (ProgressiveSettings::abandon)
    uint64_t nonFinite = 0;    ///< samples discarded because they were NaN or infinite
};

/// Renders passes into `film` (adding to what it holds). `stop` may be null; when it becomes
/// true the driver finishes the current pass and returns.
RenderStats renderProgressive(Integrator& integrator, Film& film,
                              const ProgressiveSettings& settings,
                              const std::atomic<bool>* stop = nullptr);

/// A quick look at the image before its first pass: one sample for each `block` x `block`
/// pixels (at a random point of the block), spread over the block, into `image` (width x
/// height, the integrator's raster). Not an estimate to accumulate: `view` shows it after a
/// camera move while the first pass renders. For integrators that take samples one by one
/// (sampleBatch; not those that shade whole frames in renderPass). False when `abandon` (may
/// be null) became true before it finished.
bool renderPreview(const Integrator& integrator, int width, int height, int block, uint64_t seed,
                   Image* image, const std::atomic<bool>* abandon = nullptr);

}  // namespace viscache
