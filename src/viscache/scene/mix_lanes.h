#pragma once
// The BSDFs of many shading points at once: a path tracer's round groups its vertices by the
// kinds of their lobes (LobeMix::laneSignature) and evaluates each group's LobeMix::eval and
// pdf, one vertex per lane, each with its own directions and lobe parameters (textures
// already evaluated), in Highway vectors with runtime dispatch (util/simd.h). The kernels
// compute what the lobes' scalar eval and pdf compute, in the same order of operations, so
// the two give the same bits (a test holds them to that).

#include <cstdint>

#include "viscache/util/math.h"

namespace viscache {

/// Shading points per call: a multiple of every target's lane count.
inline constexpr int kMixLanes = 16;
/// Lobes per mix.
inline constexpr int kMixLanesLobes = 5;  // LobeMix::kMaxLobes

/// The lobes that have kernels in lanes (Bxdf::laneKind). A lobe's kind code is its
/// LaneLobe, and for kMicrofacet also its Fresnel::Kind times 8.
enum class LaneLobe : uint8_t {
    kNone = 0,  ///< no kernel: its mix is evaluated one shading point at a time
    kDelta,     ///< a delta lobe: nothing in eval or pdf, only its selection weight
    kLambert,
    kOrenNayar,
    kFresnelBlend,
    kMicrofacet,
};

/// One lobe slot's parameters, one shading point per lane. What each kind reads:
/// Lambert r; OrenNayar r, a, b; FresnelBlend r (diffuse), s (specular), alphas;
/// microfacet r, alphas, and its Fresnel's eta (dielectric) or s and k (conductor's eta, k).
struct LobeLanes {
    float r[3][kMixLanes];
    float s[3][kMixLanes];
    float k[3][kMixLanes];
    float alphaX[kMixLanes], alphaY[kMixLanes];
    float a[kMixLanes], b[kMixLanes];
    float eta[kMixLanes];
};

/// Opaque mixes of one signature at up to kMixLanes shading points, and the directions to
/// evaluate them for (local shading frames, wo towards the viewer). Lanes past those that a
/// batch wrote keep what an earlier one left (zeros at first): they are evaluated and their
/// results ignored, which no floating-point exception stops.
struct MixLanes {
    uint32_t signature = 0;  ///< LobeMix::laneSignature, the same at every lane
    float weight[kMixLanesLobes][kMixLanes];
    float totalWeight[kMixLanes];
    LobeLanes lobes[kMixLanesLobes];
    float wo[3][kMixLanes], wi[3][kMixLanes];
};

/// Writes `c` into lane `lane` of a colour's three channel arrays.
inline void storeLane(float (&channels)[3][kMixLanes], Color c, int lane) {
    for (int i = 0; i < 3; ++i) channels[i][lane] = c[i];
}

/// The kinds that `signature` packs: lobe count in bits 0-2, then 5 bits per lobe (its
/// kind code), and bit 31 set (0 is no signature).
inline int signatureLobeCount(uint32_t signature) { return int(signature & 7u); }
inline uint32_t signatureKind(uint32_t signature, int lobe) {
    return (signature >> (3 + 5 * lobe)) & 31u;
}

/// LobeMix::eval(wo[k], wi[k]) and pdf(wo[k], wi[k]) at every lane k of `mixes`.
void evalMixLanes(const MixLanes& mixes, float* fr, float* fg, float* fb, float* pdf);

/// How a lobe draws a sample's direction where shading points sample in lanes
/// (Bxdf::laneDirection).
enum class LaneDirection : uint8_t {
    kNone,     ///< by the lobe's own sample, one shading point at a time
    kCosine,   ///< sampleCosineHemisphere (the diffuse lobes, FresnelBlend's diffuse half)
    kVisible,  ///< wo reflected about a GGX visible normal (TrowbridgeReitz::sampleVisible)
};

/// The directions of one LaneDirection to draw at up to kMixLanes shading points: the
/// uniform numbers, wo (local, wo.z > 0) and the GGX alphas (kVisible). Lanes past those a
/// batch wrote are evaluated and ignored, as MixLanes' are.
struct DirectionLanes {
    float u[2][kMixLanes];
    float wo[3][kMixLanes];
    float alphaX[kMixLanes], alphaY[kMixLanes];
};

/// The direction that `kind` draws at every lane of `in`, into wi, and into `valid` 1 where
/// the scalar lobe returns a sample that an opaque mix keeps (wi.z > 0), else 0: the
/// directions of the scalar sampling up to the rounding of sine and cosine (Highway's,
/// within 3 ulp, against the C library's).
void sampleDirectionLanes(LaneDirection kind, const DirectionLanes& in, float* wix, float* wiy,
                          float* wiz, float* valid);

}  // namespace viscache
