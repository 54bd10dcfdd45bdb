#pragma once
// Isotropic point light (pbrt "point").

#include "viscache/scene/light.h"

namespace viscache {

/// Point light of intensity I at a world position; a delta light.
class PointLight : public Light {
public:
    /// `position` in world space, `intensity` I (radiant intensity, W/sr per channel).
    PointLight(Vec3 position, Color intensity) : m_position(position), m_intensity(intensity) {}

    std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const override;
    /// A uniform direction from the position; each ray carries the flux 4 pi I.
    std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const override;
    /// Always 0: no direction sampled by a BSDF can hit a point.
    float pdfLi(Vec3, Vec3, Vec3, Vec3) const override { return 0.0f; }
    bool isDelta() const override { return true; }
    /// 4 pi * luminance(I).
    float power() const override;
    std::string typeName() const override { return "point"; }

    Vec3 position() const { return m_position; }

private:
    Vec3 m_position;
    Color m_intensity;
};

}  // namespace viscache
