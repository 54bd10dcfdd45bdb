#pragma once
// Small pieces shared by the light types: parameter conventions, scene extent and the
// connection from a receiver to a point on a light.

#include <optional>

#include "viscache/scene/light.h"
#include "viscache/util/frame.h"
#include "viscache/util/sampling.h"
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

/// Origin of a ray entering the scene along unit `dir` from a distant or infinite light: a
/// uniform point (`u` in [0,1)^2) on the disc of `radius` about `centre`, perpendicular to
/// dir and `radius` behind the centre, so every ray towards the scene's bounding sphere
/// starts there. Its area density is 1 / (pi radius^2).
inline Vec3 originOnSceneDisc(Vec3 centre, float radius, Vec3 dir, Vec2 u) {
    Frame frame = Frame::fromNormal(dir);
    Vec2 d = sampleConcentricDisk(u);
    return centre + (frame.t * d.x + frame.b * d.y - dir) * radius;
}

/// A LightSample with wi and distance set for the segment from receiver `p` to light point
/// `x` (Li, pdf and delta left to the caller); nullopt when they coincide, where the
/// 1/distance^2 of point lights and the solid-angle pdf of area lights are infinite.
inline std::optional<LightSample> sampleTowards(Vec3 p, Vec3 x) {
    Vec3 d = x - p;
    float dist2 = lengthSquared(d);
    if (!(dist2 > 0)) return std::nullopt;
    float dist = std::sqrt(dist2);
    LightSample s;
    s.wi = d / dist;
    s.distance = dist;
    return s;
}

}  // namespace viscache::detail
