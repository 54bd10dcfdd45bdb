#pragma once
// Options of the `ir` integrator, shared by `render`, `compare` and `bench ir`.

#include <string>

#include "commands.h"
#include "viscache/render/instant_radiosity.h"

namespace viscache::cli {

struct IrOptions {
    int vpls = 500;                   ///< --vpls: light paths per frame
    float clamp = kDefaultVplClamp;   ///< --clamp
    std::string visibility = "exact"; ///< --vpl-visibility
};

/// Adds --vpls, --clamp and --vpl-visibility (`withVisibility`: bench ir measures all three).
void addIrOptions(CLI::App& cmd, IrOptions& options, bool withVisibility = true);
/// `settings` drawing each pixel's camera samples from `sampler`, with ray differentials for
/// a sample spacing of `sampleSpacing` pixels (PathTracerSettings::sampleSpacing).
inline InstantRadiositySettings withSampler(InstantRadiositySettings settings,
                                            const SamplerDesc& sampler, float sampleSpacing) {
    settings.sampler = sampler;
    settings.sampleSpacing = sampleSpacing;
    return settings;
}

/// The settings the options describe, for camera paths of `maxDepth` bounces, cache maps of
/// resolution `mapResolution` and `refineSteps` refinement steps per frame (negative: 1).
InstantRadiositySettings irSettings(const IrOptions& options, int maxDepth, int mapResolution,
                                    int refineSteps);

}  // namespace viscache::cli
