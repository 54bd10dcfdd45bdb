#pragma once
// Small pieces shared by the light types: parameter conventions and scene extent.

#include "viscache/scene/params.h"
#include "viscache/util/math.h"

namespace viscache::detail {

/// pbrt's "scale" of a light: a spectrum in pbrt-v3 ("rgb scale" or "spectrum scale"), a
/// float in pbrt-v4 files; both are accepted. Default 1.
inline Color lightScale(const ParamSet& params) {
    std::string type = params.typeOf("scale");
    if (type == "float" || type == "integer") return Color(params.getFloat("scale", 1.0f));
    return params.getRGB("scale", Color(1.0f));
}

/// Radius of the bounding sphere of the box [lo, hi] about its centre (pbrt-v3's
/// Bounds3::BoundingSphere); distant and infinite lights scale their power by it.
inline float boundingSphereRadius(Vec3 lo, Vec3 hi) {
    Vec3 centre = (lo + hi) * 0.5f;
    float r = distance(centre, hi);
    return std::isfinite(r) ? r : 0.0f;
}

}  // namespace viscache::detail
