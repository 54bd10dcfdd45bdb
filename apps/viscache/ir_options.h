#pragma once
// Options of the `ir` integrator, shared by `render`, `compare` and `bench ir`.

#include <string>

#include "commands.h"
#include "viscache/render/instant_radiosity.h"
#include "viscache/render/path_tracer.h"

namespace viscache::cli {

struct IrOptions {
    int vpls = 500;                   ///< --vpls: light paths per frame
    float clamp = kDefaultVplClamp;   ///< --clamp
    std::string visibility = "exact"; ///< --vpl-visibility
};

/// Adds --vpls, --clamp and --vpl-visibility (`withVisibility`: bench ir measures all three).
void addIrOptions(CLI::App& cmd, IrOptions& options, bool withVisibility = true);
/// The settings the options describe, for camera paths as deep as `path`'s, with its ray
/// differentials (sample spacing), cache maps of resolution `mapResolution` and
/// `refineSteps` refinement steps per frame (negative: 1). The sampler stays random.
InstantRadiositySettings irSettings(const IrOptions& options, const PathTracerSettings& path,
                                    int mapResolution, int refineSteps);

}  // namespace viscache::cli
