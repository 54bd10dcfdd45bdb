#pragma once
// One scattering lobe with fixed parameters (textures already evaluated), in the local
// shading frame. Materials combine lobes with a LobeMix; lobes live on the stack.

#include <optional>

#include "viscache/scene/bxdf_lanes.h"
#include "viscache/scene/material.h"
#include "viscache/scene/mix_lanes.h"

namespace viscache {

/// A BSDF lobe. Non-delta lobes return only wi (and eta) from `sample`: the LobeMix fills f and
/// pdf from eval/pdf of all lobes so that samples and evaluations agree exactly. Delta lobes
/// return a complete BsdfSample (material.h's delta convention) and zero from eval/pdf.
class Bxdf {
public:
    Bxdf(const Bxdf&) = default;
    Bxdf& operator=(const Bxdf&) = default;

    /// BSDF value without the cosine; zero for delta lobes.
    virtual Color eval(Vec3 wo, Vec3 wi) const = 0;
    /// Solid-angle density of `sample`; zero for delta lobes.
    virtual float pdf(Vec3 wo, Vec3 wi) const = 0;
    /// Samples wi; `uc` is a uniform number for a discrete choice inside the lobe.
    virtual std::optional<BsdfSample> sample(Vec3 wo, float uc, Vec2 u) const = 0;
    /// True if the lobe is a Dirac delta (mirror, smooth glass, pass-through).
    virtual bool isDelta() const = 0;
    /// Adds eval(wo, wi[k]) to out[k] for every direction of the batch: one call per
    /// direction here, lanes in the lobes that instant radiosity meets most (bxdf_lanes.h).
    virtual void evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const;
    /// This lobe's kind code where shading points are evaluated in lanes, one per lane
    /// (mix_lanes.h): LaneLobe::kNone for a lobe without a kernel there.
    virtual uint32_t laneKind() const {
        return uint32_t(isDelta() ? LaneLobe::kDelta : LaneLobe::kNone);
    }
    /// How this lobe draws its direction for `uc` where shading points sample in lanes
    /// (mix_lanes.h), with its GGX alphas for LaneDirection::kVisible; kNone: by `sample`.
    virtual LaneDirection laneDirection(float uc, float* alphaX, float* alphaY) const {
        (void)uc;
        (void)alphaX;
        (void)alphaY;
        return LaneDirection::kNone;
    }
    /// Writes this lobe's parameters into lane `lane` of `lanes` (kinds with a kernel).
    virtual void packLane(LobeLanes& lanes, int lane) const {
        (void)lanes;
        (void)lane;
    }

protected:
    Bxdf() = default;
    // Not virtual and trivial: lobes are placed in a LobeMix's buffer and never deleted
    // through a base pointer.
    ~Bxdf() = default;
};

/// Runs `f(wo, wi)` with both directions mirrored to wo's positive side: reflection lobes
/// are written for wo.z > 0 and become two-sided this way (transmissive materials are hit
/// from behind; opaque ones are cut to the upper hemisphere by the LobeMix).
template <typename F>
inline auto withUpperWo(Vec3 wo, Vec3 wi, F&& f) {
    if (wo.z < 0) {
        wo.z = -wo.z;
        wi.z = -wi.z;
    }
    return f(wo, wi);
}

/// The sampling counterpart of withUpperWo for non-delta reflection lobes: `f(o)` samples a
/// direction on the upper side for wo mirrored to z > 0 (nullopt: no sample); the result is
/// mirrored back to wo's side. No sample for grazing wo (z = 0: no side to reflect to).
template <typename F>
inline std::optional<BsdfSample> sampleWithUpperWo(Vec3 wo, F&& f) {
    if (wo.z == 0) return std::nullopt;
    std::optional<Vec3> wi = f(Vec3(wo.x, wo.y, std::abs(wo.z)));
    if (!wi) return std::nullopt;
    if (wo.z < 0) wi->z = -wi->z;
    BsdfSample s;
    s.wi = *wi;
    return s;
}

}  // namespace viscache
