#include "ir_options.h"

#include "viscache/util/error.h"

namespace viscache::cli {

void addIrOptions(CLI::App& cmd, IrOptions& o, bool withVisibility) {
    cmd.add_option("--vpls", o.vpls, "ir: light paths traced per frame (each deposits VPLs)")
        ->check(CLI::Range(1, 1 << 24))
        ->capture_default_str();
    cmd.add_option("--clamp", o.clamp,
                   "ir: geometry term G = cos cos / max(d^2, (C r)^2), r the scene's bounding "
                   "radius (0: no clamping)")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
    cmd.add_flag("--no-pixel-end", o.noPixelEnd,
                 "ir with cache visibility: a VPL that none of its records sees keeps their "
                 "answers (the paper's), not each pixel's own record's");
    if (withVisibility)
        cmd.add_option("--vpl-visibility", o.visibility,
                       "ir: visibility of VPLs from exact rays, one shadow map per VPL, or the cache")
            ->check(CLI::IsMember({"exact", "shadowmap", "cache"}))
            ->capture_default_str();
}

InstantRadiositySettings irSettings(const IrOptions& o, const PathTracerSettings& path,
                                    const SamplerDesc& sampler, int mapResolution,
                                    int refineSteps) {
    auto v = parseVplVisibility(o.visibility);
    if (!v) throw Error("--vpl-visibility " + o.visibility + ": expected exact, shadowmap or cache");
    return irSettingsFor({o.vpls, o.clamp, *v, !o.noPixelEnd}, path, sampler, mapResolution,
                         refineSteps);
}

}  // namespace viscache::cli
