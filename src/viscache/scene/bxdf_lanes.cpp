// Compiled once per Highway target (foreach_target.h re-includes this file). Reflection
// lobes are two-sided: with wo below the surface both directions are mirrored (withUpperWo),
// which for one wo per batch is one decision for the whole batch.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/scene/bxdf_lanes.cpp"
#include "viscache/scene/bxdf_lanes.h"

#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "viscache/scene/lobe_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

/// Adds c * s (per channel) to out[k .. k + lanes) where `keep`.
HWY_INLINE void AddColor(D d, hn::Mask<D> keep, Color c, V s, ColorBatch out, size_t k) {
    hn::StoreU(
        hn::Add(hn::LoadU(d, out.r + k), hn::IfThenElseZero(keep, hn::Mul(hn::Set(d, c.r), s))), d,
        out.r + k);
    hn::StoreU(
        hn::Add(hn::LoadU(d, out.g + k), hn::IfThenElseZero(keep, hn::Mul(hn::Set(d, c.g), s))), d,
        out.g + k);
    hn::StoreU(
        hn::Add(hn::LoadU(d, out.b + k), hn::IfThenElseZero(keep, hn::Mul(hn::Set(d, c.b), s))), d,
        out.b + k);
}

/// The batch's directions with wo mirrored to its upper side (withUpperWo): z flips with wo.
struct Upper {
    V x, y, z;
    hn::Mask<D> same;  // sameHemisphere(wo, wi)
};
HWY_INLINE Upper LoadUpper(D d, Vec3 wo, const DirectionBatch& wi, size_t k) {
    Upper u;
    u.x = hn::LoadU(d, wi.x + k);
    u.y = hn::LoadU(d, wi.y + k);
    const V z = hn::LoadU(d, wi.z + k);
    u.same = hn::Gt(hn::Mul(hn::Set(d, wo.z), z), hn::Zero(d));
    u.z = wo.z < 0 ? hn::Neg(z) : z;
    return u;
}

void Lambert(Color r, Vec3 wo, const DirectionBatch& wi, ColorBatch out) {
    const D d;
    const Color value = r * kInvPi;
    for (size_t k = 0; k < size_t(wi.count); k += hn::Lanes(d)) {
        const V z = hn::LoadU(d, wi.z + k);
        AddColor(d, hn::Gt(hn::Mul(hn::Set(d, wo.z), z), hn::Zero(d)), value, hn::Set(d, 1.0f), out,
                 k);
    }
}

void FresnelBlend(Color rd, Color rs, float ax, float ay, Vec3 wo, const DirectionBatch& wi,
                  ColorBatch out) {
    const D d;
    const Vec3 o(wo.x, wo.y, std::abs(wo.z));
    const Color diffuseScale = rd * (Color(1) - rs) * (28.0f / (23.0f * kPi));
    const float fadeO = 1 - [&] {
        float m = clamp(1 - 0.5f * o.z, 0.0f, 1.0f), m2 = m * m;
        return m2 * m2 * m;
    }();
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    for (size_t k = 0; k < size_t(wi.count); k += hn::Lanes(d)) {
        const Upper i = LoadUpper(d, wo, wi, k);
        // Ashikhmin-Shirley's diffuse term: energy the coat does not reflect.
        const V fade = hn::Mul(hn::Sub(one, SchlickWeight(d, hn::Mul(hn::Set(d, 0.5f), i.z))),
                               hn::Set(d, fadeO));
        const V mx = hn::Add(hn::Set(d, o.x), i.x), my = hn::Add(hn::Set(d, o.y), i.y),
                mz = hn::Add(hn::Set(d, o.z), i.z);
        const V len2 = hn::Add(hn::Add(hn::Mul(mx, mx), hn::Mul(my, my)), hn::Mul(mz, mz));
        const auto hasHalf = hn::Gt(len2, zero);
        const V invLen = hn::Div(one, hn::Sqrt(hn::IfThenElse(hasHalf, len2, one)));
        const V wx = hn::Mul(mx, invLen), wy = hn::Mul(my, invLen), wz = hn::Mul(mz, invLen);
        const V cosIm = hn::Add(hn::Add(hn::Mul(i.x, wx), hn::Mul(i.y, wy)), hn::Mul(i.z, wz));
        const V sw = SchlickWeight(d, cosIm);
        const V den =
            hn::Mul(hn::Mul(hn::Set(d, 4.0f), hn::Abs(cosIm)), hn::Max(i.z, hn::Set(d, o.z)));
        const V spec = hn::IfThenElseZero(
            hasHalf, hn::Div(GgxD(d, wx, wy, wz, hn::Set(d, ax), hn::Set(d, ay)), den));
        // schlick = rs + (1 - rs) sw, per channel.
        for (int c = 0; c < 3; ++c) {
            float* dst = c == 0 ? out.r : c == 1 ? out.g : out.b;
            const V s = hn::Add(hn::Set(d, rs[c]), hn::Mul(hn::Set(d, 1.0f - rs[c]), sw));
            const V value = hn::Add(hn::Mul(hn::Set(d, diffuseScale[c]), fade), hn::Mul(s, spec));
            hn::StoreU(hn::Add(hn::LoadU(d, dst + k), hn::IfThenElseZero(i.same, value)), d,
                       dst + k);
        }
    }
}

void MicrofacetReflection(Color r, float ax, float ay, const Fresnel& fresnel, Vec3 wo,
                          const DirectionBatch& wi, ColorBatch out) {
    const D d;
    const Vec3 o(wo.x, wo.y, std::abs(wo.z));
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const V lambdaO = GgxLambda(d, hn::Set(d, o.x), hn::Set(d, o.y), hn::Set(d, o.z),
                                hn::Set(d, ax), hn::Set(d, ay));
    for (size_t k = 0; k < size_t(wi.count); k += hn::Lanes(d)) {
        const Upper i = LoadUpper(d, wo, wi, k);
        const V mx = hn::Add(hn::Set(d, o.x), i.x), my = hn::Add(hn::Set(d, o.y), i.y),
                mz = hn::Add(hn::Set(d, o.z), i.z);
        const V len2 = hn::Add(hn::Add(hn::Mul(mx, mx), hn::Mul(my, my)), hn::Mul(mz, mz));
        const auto keep = hn::And(i.same, hn::Gt(len2, zero));
        const V invLen = hn::Div(one, hn::Sqrt(hn::IfThenElse(keep, len2, one)));
        const V wx = hn::Mul(mx, invLen), wy = hn::Mul(my, invLen), wz = hn::Mul(mz, invLen);
        const V cosIm = hn::Add(hn::Add(hn::Mul(i.x, wx), hn::Mul(i.y, wy)), hn::Mul(i.z, wz));
        const V g =
            hn::Div(one, hn::Add(hn::Add(one, lambdaO),
                                 GgxLambda(d, i.x, i.y, i.z, hn::Set(d, ax), hn::Set(d, ay))));
        const V s = hn::Div(hn::Mul(GgxD(d, wx, wy, wz, hn::Set(d, ax), hn::Set(d, ay)), g),
                            hn::Mul(hn::Mul(hn::Set(d, 4.0f), hn::Set(d, o.z)), i.z));
        for (int c = 0; c < 3; ++c) {
            float* dst = c == 0 ? out.r : c == 1 ? out.g : out.b;
            V f = one;
            if (fresnel.kind == Fresnel::Kind::Conductor)
                f = FrConductor(d, cosIm, hn::Set(d, fresnel.etaC[c]), hn::Set(d, fresnel.k[c]));
            else if (fresnel.kind == Fresnel::Kind::Dielectric)
                f = FrDielectric(d, cosIm, hn::Set(d, fresnel.eta));
            const V value = hn::Mul(hn::Mul(hn::Set(d, r[c]), f), s);
            hn::StoreU(hn::Add(hn::LoadU(d, dst + k), hn::IfThenElseZero(keep, value)), d, dst + k);
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(Lambert);
HWY_EXPORT(FresnelBlend);
HWY_EXPORT(MicrofacetReflection);

namespace lanes {

void lambert(Color r, Vec3 wo, const DirectionBatch& wi, ColorBatch out) {
    HWY_DYNAMIC_DISPATCH(Lambert)(r, wo, wi, out);
}

void fresnelBlend(Color rd, Color rs, float alphaX, float alphaY, Vec3 wo, const DirectionBatch& wi,
                  ColorBatch out) {
    HWY_DYNAMIC_DISPATCH(FresnelBlend)(rd, rs, alphaX, alphaY, wo, wi, out);
}

void microfacetReflection(Color r, float alphaX, float alphaY, const Fresnel& fresnel, Vec3 wo,
                          const DirectionBatch& wi, ColorBatch out) {
    HWY_DYNAMIC_DISPATCH(MicrofacetReflection)(r, alphaX, alphaY, fresnel, wo, wi, out);
}

}  // namespace lanes
}  // namespace viscache
#endif
