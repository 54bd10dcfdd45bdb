#pragma once
// Directional light (pbrt "distant"): parallel rays, e.g. the sun.

#include "viscache/scene/light.h"

namespace viscache {

/// Radiance L arriving from the single world direction `towardsLight`; a delta light.
class DistantLight : public Light {
public:
    /// `towardsLight` points from the scene to the light (pbrt: from - to); normalised here.
    DistantLight(Vec3 towardsLight, Color L) : m_wLight(normalize(towardsLight)), m_L(L) {}

    /// Records the scene's bounding radius for power().
    void preprocess(Vec3 sceneMin, Vec3 sceneMax) override;
    /// wi = towardsLight, Li = L, distance = kInfinity, pdf 1.
    std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const override;
    /// Always 0: delta light.
    float pdfLi(Vec3, Vec3, Vec3, Vec3) const override { return 0.0f; }
    /// Rays along -towardsLight from a uniform point on the disc of the scene's bounding
    /// radius that faces the light: weight L * pi R^2 (pdfDir 1: a delta direction).
    std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const override;
    bool isDelta() const override { return true; }
    /// pbrt-v3: luminance(L) * pi * R^2, R the scene's bounding-sphere radius (the flux
    /// through the scene's silhouette); 0 before preprocess.
    float power() const override;
    std::string typeName() const override { return "distant"; }

    Vec3 direction() const { return m_wLight; }

private:
    Vec3 m_wLight;
    Color m_L;
    float m_sceneRadius = 0;
    Vec3 m_sceneCentre;
};

}  // namespace viscache
