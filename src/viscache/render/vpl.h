#pragma once
// Virtual point lights (Keller 1997): light paths traced from the scene's lights deposit a
// VPL at every diffuse or glossy bounce; instant radiosity (SPEC 8) lights pixels from them.

#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/light_sampler.h"
#include "viscache/util/frame.h"

namespace viscache {

/// A VPL: the light arriving at a surface point, re-emitted through the point's BSDF.
struct Vpl {
    Vec3 p;              ///< position
    Vec3 ng;             ///< unit geometric normal on the lit side
    Frame frame;         ///< shading frame (z = shading normal on the lit side)
    Vec3 woLocal;        ///< towards where the light came from, in `frame`
    Vec2 uv;
    uint32_t materialId = kInvalidId;
    Color power;         ///< flux arriving (already divided by the number of light paths)
    int depth = 1;       ///< bounces of its light path so far (1: first hit)
    bool lambertian = false;  ///< BSDF is albedo / pi (then `albedo` holds it)
    Color albedo;
};

/// Settings of light tracing.
struct VplSettings {
    int paths = 500;     ///< light paths per frame (VPLs are deposited along each)
    int maxDepth = 4;    ///< VPLs at bounces 1 .. maxDepth (camera paths get one more bounce)
    int rrDepth = 2;     ///< Russian roulette after this many bounces
};

/// Traces settings.paths light paths (lights chosen by power, rays sampled by
/// Light::sampleLe) and returns their VPLs. Deterministic for `seed`; runs in parallel.
/// Specular vertices continue the path without a VPL; transmissive ones (curtains) get one
/// that re-emits by reflection only.
std::vector<Vpl> traceVpls(const EmbreeScene& accel, const LightSampler& lights,
                           const VplSettings& settings, uint64_t seed);

}  // namespace viscache
