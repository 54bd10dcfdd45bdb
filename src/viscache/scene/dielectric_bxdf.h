#pragma once
// A dielectric interface (glass): Fresnel-weighted reflection and refraction, either smooth
// (two deltas) or rough (Walter et al. 2007 GGX microfacet model, pbrt-v4's formulation).

#include "viscache/scene/bxdf.h"
#include "viscache/scene/microfacet.h"

namespace viscache {

/// Reflection scaled by Kr and transmission scaled by Kt through an interface of relative
/// index `eta` (inside over outside; the inside is z < 0). Transmitted radiance is scaled by
/// 1 / eta'^2 (pbrt's radiance transport mode). Reflection and refraction are chosen with
/// probabilities proportional to F Kr and (1 - F) Kt (F alone for white Kr, Kt).
class DielectricBxdf final : public Bxdf {
public:
    /// `smooth` selects the delta form; `distribution` is then unused.
    DielectricBxdf(Color kr, Color kt, float eta, TrowbridgeReitz distribution, bool smooth)
        : m_kr(kr), m_kt(kt), m_eta(eta), m_distribution(distribution), m_smooth(smooth) {}
    Color eval(Vec3 wo, Vec3 wi) const override;
    float pdf(Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return m_smooth; }

private:
    /// Probability of choosing reflection for Fresnel reflectance `f`.
    float reflectProbability(float f) const;
    /// Generalised half vector of (wo, wi) facing +z and the eta' crossed; false if the pair
    /// cannot be connected by one microfacet (back-facing facets, grazing directions).
    bool halfVector(Vec3 wo, Vec3 wi, Vec3& wm, float& etap) const;
    std::optional<BsdfSample> sampleSmooth(Vec3 wo, float uc) const;

    Color m_kr, m_kt;
    float m_eta;
    TrowbridgeReitz m_distribution;
    bool m_smooth;
};

}  // namespace viscache
