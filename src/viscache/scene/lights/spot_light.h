#pragma once
// Spot light (pbrt "spot"): a point light restricted to a cone with a soft edge.

#include "viscache/scene/light.h"
#include "viscache/util/transform.h"

namespace viscache {

/// Spot light at the origin of `spotToWorld` shining along its +z, with pbrt-v3's falloff:
/// full intensity inside coneangle - conedelta, zero outside coneangle, and in between
/// delta^4 with delta = (cos theta - cos total) / (cos start - cos total). (pbrt-v4 uses a
/// smoothstep there; files written for pbrt-v3 expect the quartic.)
class SpotLight : public Light {
public:
    /// `coneAngleDeg` is the total half-angle, `coneDeltaDeg` the width of the soft edge.
    SpotLight(const Transform& spotToWorld, Color intensity, float coneAngleDeg,
              float coneDeltaDeg);

    std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const override;
    /// A uniform direction inside the cone (as pbrt-v3), weighted by the falloff.
    std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const override;
    /// Always 0: delta light.
    float pdfLi(Vec3, Vec3, Vec3, Vec3) const override { return 0.0f; }
    bool isDelta() const override { return true; }
    /// pbrt-v3: luminance(I) * 2 pi * (1 - (cos start + cos total) / 2).
    float power() const override;
    std::string typeName() const override { return "spot"; }

    /// Fraction of I emitted towards world direction `w` (from the light outwards).
    float falloff(Vec3 w) const;
    Vec3 position() const { return m_position; }

private:
    Transform m_worldToSpot;  // keeps spot-to-world as its inverse
    Vec3 m_position;
    Color m_intensity;
    float m_cosTotalWidth;
    float m_cosFalloffStart;
};

}  // namespace viscache
