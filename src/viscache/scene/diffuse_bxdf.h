#pragma once
// Diffuse reflection lobes: Lambertian and pbrt-v3's Oren-Nayar (rough diffuse).

#include "viscache/scene/bxdf.h"

namespace viscache {

/// Lambertian reflection R / pi, sampled by the cosine; two-sided (see withUpperWo).
class LambertBxdf final : public Bxdf {
public:
    explicit LambertBxdf(Color r) : m_r(r) {}
    Color eval(Vec3 wo, Vec3 wi) const override;
    void evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const override {
        lanes::lambert(m_r, wo, wi, out);
    }
    float pdf(Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return false; }
    uint32_t laneKind() const override { return uint32_t(LaneLobe::kLambert); }
    void packLane(LobeLanes& lanes, int lane) const override;
    LaneDirection laneDirection(float, float*, float*) const override {
        return LaneDirection::kCosine;
    }

private:
    Color m_r;
};

/// Oren-Nayar reflection (pbrt-v3's qualitative model) with slope deviation `sigmaDegrees`.
class OrenNayarBxdf final : public Bxdf {
public:
    OrenNayarBxdf(Color r, float sigmaDegrees);
    Color eval(Vec3 wo, Vec3 wi) const override;
    float pdf(Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const override;
    bool isDelta() const override { return false; }
    uint32_t laneKind() const override { return uint32_t(LaneLobe::kOrenNayar); }
    void packLane(LobeLanes& lanes, int lane) const override;
    LaneDirection laneDirection(float, float*, float*) const override {
        return LaneDirection::kCosine;
    }

private:
    Color m_r;
    float m_a, m_b;
};

}  // namespace viscache
