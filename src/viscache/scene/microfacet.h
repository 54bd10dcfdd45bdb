#pragma once
// The Trowbridge-Reitz (GGX) microfacet distribution with Smith height-correlated masking and
// visible-normal sampling (Heitz 2018), in the local shading frame.

#include "viscache/util/math.h"

namespace viscache {

/// Anisotropic GGX distribution of microfacet normals; alpha_x along the tangent, alpha_y
/// along the bitangent.
class TrowbridgeReitz {
public:
    /// Alphas below kMinAlpha are raised to it: D stays finite in float (D(n) = 1/(pi a^2)).
    static constexpr float kMinAlpha = 1e-4f;
    /// Below this alpha, materials use a delta (specular) lobe instead: the GGX lobe is then
    /// narrower than float direction precision can sample and evaluate consistently.
    static constexpr float kSmoothAlpha = 1e-3f;

    TrowbridgeReitz(float alphaX, float alphaY);

    /// pbrt-v3's RoughnessToAlpha: maps the perceptual "roughness" parameter to alpha.
    static float roughnessToAlpha(float roughness);
    /// True if the caller should treat this distribution as a perfect mirror (see kSmoothAlpha).
    static bool effectivelySmooth(float alphaX, float alphaY) {
        return std::max(alphaX, alphaY) < kSmoothAlpha;
    }

    float alphaX() const { return m_alphaX; }
    float alphaY() const { return m_alphaY; }

    /// Normal distribution D(wm) (zero below the surface); integrates D(wm) cos(wm) to 1.
    float d(Vec3 wm) const;
    /// Smith Lambda(w); infinite for grazing w.
    float lambda(Vec3 w) const;
    /// Smith masking G1(w) = 1 / (1 + Lambda(w)).
    float g1(Vec3 w) const { return 1 / (1 + lambda(w)); }
    /// Height-correlated masking-shadowing G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)).
    float g(Vec3 wo, Vec3 wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    /// Distribution of normals visible from w: G1(w) max(0, w.wm) D(wm) / |w.z| (w is
    /// mirrored into the upper hemisphere first, as sampleVisible does).
    float visibleD(Vec3 w, Vec3 wm) const;
    /// Samples a microfacet normal (upper hemisphere) from visibleD(w, .) (Heitz 2018).
    Vec3 sampleVisible(Vec3 w, Vec2 u) const;

private:
    float m_alphaX, m_alphaY;
};

}  // namespace viscache
