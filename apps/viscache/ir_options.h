#pragma once
// Options of the `ir` integrator, shared by `render`, `compare` and `bench ir`.

#include <string>

#include "commands.h"
#include "viscache/render/integrator_factory.h"

namespace viscache::cli {

struct IrOptions {
    int vpls = 500;                   ///< --vpls: light paths per frame
    float clamp = kDefaultVplClamp;   ///< --clamp
    std::string visibility = "exact"; ///< --vpl-visibility
    bool noPixelEnd = false;          ///< --no-pixel-end
};

/// Adds --vpls, --clamp, --no-pixel-end and --vpl-visibility (`withVisibility`: bench ir
/// measures all three).
void addIrOptions(CLI::App& cmd, IrOptions& options, bool withVisibility = true);
/// The settings the options describe (irSettingsFor, after checking --vpl-visibility).
InstantRadiositySettings irSettings(const IrOptions& options, const PathTracerSettings& path,
                                    const SamplerDesc& sampler, int mapResolution,
                                    int refineSteps);

}  // namespace viscache::cli
