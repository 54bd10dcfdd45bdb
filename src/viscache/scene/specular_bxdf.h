#pragma once
// Delta lobes: perfect mirror reflection, smooth refraction through a single interface and
// the straight pass-through of uber's opacity.

#include "viscache/scene/bxdf.h"
#include "viscache/scene/fresnel.h"

namespace viscache {

/// Mirror reflection weighted by R and a Fresnel term.
class SpecularReflectionBxdf final : public Bxdf {
public:
    SpecularReflectionBxdf(Color r, Fresnel fresnel) : m_r(r), m_fresnel(fresnel) {}
    Color eval(Vec3, Vec3) const override { return {}; }
    float pdf(Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return true; }

private:
    Color m_r;
    Fresnel m_fresnel;
};

/// Smooth refraction weighted by T (1 - F) into a dielectric of relative index `eta`, with
/// the radiance scaling 1 / eta'^2 of pbrt-v3's radiance transport mode.
class SpecularTransmissionBxdf final : public Bxdf {
public:
    SpecularTransmissionBxdf(Color t, float eta) : m_t(t), m_eta(eta) {}
    Color eval(Vec3, Vec3) const override { return {}; }
    float pdf(Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return true; }

private:
    Color m_t;
    float m_eta;
};

/// Light continuing straight through the surface (wi = -wo) with weight T: pbrt-v3 uber's
/// (1 - opacity) lobe, a transmission with eta 1 and no Fresnel.
class PassThroughBxdf final : public Bxdf {
public:
    explicit PassThroughBxdf(Color t) : m_t(t) {}
    Color eval(Vec3, Vec3) const override { return {}; }
    float pdf(Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return true; }

private:
    Color m_t;
};

}  // namespace viscache
