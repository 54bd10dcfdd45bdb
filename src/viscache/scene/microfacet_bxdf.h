#pragma once
// Rough specular reflection off GGX microfacets (metal, plastic and uber coats).

#include "viscache/scene/bxdf.h"
#include "viscache/scene/fresnel.h"
#include "viscache/scene/microfacet.h"

namespace viscache {

/// Torrance-Sparrow reflection R D G2 F / (4 cos_o cos_i), sampled from the visible normals;
/// two-sided (see withUpperWo).
class MicrofacetReflectionBxdf final : public Bxdf {
public:
    MicrofacetReflectionBxdf(Color r, TrowbridgeReitz distribution, Fresnel fresnel)
        : m_r(r), m_distribution(distribution), m_fresnel(fresnel) {}
    Color eval(Vec3 wo, Vec3 wi) const override;
    void evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const override {
        lanes::microfacetReflection(m_r, m_distribution.alphaX(), m_distribution.alphaY(),
                                    m_fresnel, wo, wi, out);
    }
    float pdf(Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return false; }
    uint32_t laneKind() const override {
        return uint32_t(LaneLobe::kMicrofacet) | uint32_t(m_fresnel.kind) << 3;
    }
    void packLane(LobeLanes& lanes, int lane) const override;
    LaneDirection laneDirection(float, float* alphaX, float* alphaY) const override {
        *alphaX = m_distribution.alphaX();
        *alphaY = m_distribution.alphaY();
        return LaneDirection::kVisible;
    }

private:
    Color m_r;
    TrowbridgeReitz m_distribution;
    Fresnel m_fresnel;
};

}  // namespace viscache
