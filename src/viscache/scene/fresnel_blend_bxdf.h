#pragma once
// pbrt-v3's FresnelBlend (Ashikhmin and Shirley 2000): a diffuse substrate under a glossy
// coat, the "substrate" material.

#include "viscache/scene/bxdf.h"
#include "viscache/scene/microfacet.h"

namespace viscache {

/// Ashikhmin-Shirley BRDF with diffuse Rd, specular Rs (Schlick Fresnel) and a GGX
/// distribution; sampled half by the cosine, half by visible normals. Two-sided.
class FresnelBlendBxdf final : public Bxdf {
public:
    FresnelBlendBxdf(Color rd, Color rs, TrowbridgeReitz distribution)
        : m_rd(rd), m_rs(rs), m_distribution(distribution) {}
    Color eval(Vec3 wo, Vec3 wi) const override;
    void evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const override {
        lanes::fresnelBlend(m_rd, m_rs, m_distribution.alphaX(), m_distribution.alphaY(), wo, wi,
                            out);
    }
    float pdf(Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return false; }
    uint32_t laneKind() const override { return uint32_t(LaneLobe::kFresnelBlend); }
    void packLane(LobeLanes& lanes, int lane) const override;
    LaneDirection laneDirection(float uc, float* alphaX, float* alphaY) const override {
        if (uc < 0.5f) return LaneDirection::kCosine;
        *alphaX = m_distribution.alphaX();
        *alphaY = m_distribution.alphaY();
        return LaneDirection::kVisible;
    }

private:
    Color m_rd, m_rs;
    TrowbridgeReitz m_distribution;
};

}  // namespace viscache
