// The lobes' shared terms in Highway lanes, one value per lane: Schlick's weight, GGX's D and
// Lambda, and the dielectric and conductor Fresnel terms, as scene/microfacet.cpp and
// scene/fresnel.h compute them, in the same order of operations. Used by bxdf_lanes.cpp (one
// shading point, many directions) and mix_lanes.cpp (a shading point per lane); a scalar
// parameter is passed as a vector of it (hn::Set), which rounds alike.
// Per-target code: include it after hwy/foreach_target.h and hwy/highway.h, as Highway's
// -inl.h headers are (the guard toggles once per target).
#if defined(VISCACHE_SCENE_LOBE_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISCACHE_SCENE_LOBE_LANES_INL_H_
#undef VISCACHE_SCENE_LOBE_LANES_INL_H_
#else
#define VISCACHE_SCENE_LOBE_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include "viscache/util/math.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// (1 - c)^5 with 1 - c clamped to [0, 1] (schlickWeight).
template <class D, class V = hn::Vec<D>>
HWY_INLINE V SchlickWeight(D d, V c) {
    const V m = hn::Min(hn::Max(hn::Sub(hn::Set(d, 1.0f), c), hn::Zero(d)), hn::Set(d, 1.0f));
    const V m2 = hn::Mul(m, m);
    return hn::Mul(hn::Mul(m2, m2), m);
}

/// TrowbridgeReitz::d for unit microfacet normals (0 for wm.z <= 0).
template <class D, class V = hn::Vec<D>>
HWY_INLINE V GgxD(D d, V x, V y, V z, V ax, V ay) {
    const V sx = hn::Div(x, ax), sy = hn::Div(y, ay);
    const V e = hn::Add(hn::Add(hn::Mul(sx, sx), hn::Mul(sy, sy)), hn::Mul(z, z));
    const V den = hn::Mul(hn::Mul(hn::Mul(hn::Mul(hn::Set(d, kPi), ax), ay), e), e);
    return hn::IfThenElseZero(hn::Gt(z, hn::Zero(d)), hn::Div(hn::Set(d, 1.0f), den));
}

/// TrowbridgeReitz::lambda (infinite for z = 0).
template <class D, class V = hn::Vec<D>>
HWY_INLINE V GgxLambda(D d, V x, V y, V z, V ax, V ay) {
    const V z2 = hn::Mul(z, z);
    const V sx = hn::Mul(ax, x), sy = hn::Mul(ay, y);
    const V a2Tan2 = hn::Div(hn::Add(hn::Mul(sx, sx), hn::Mul(sy, sy)), z2);
    const V value = hn::Div(hn::Sub(hn::Sqrt(hn::Add(hn::Set(d, 1.0f), a2Tan2)), hn::Set(d, 1.0f)),
                            hn::Set(d, 2.0f));
    return hn::IfThenElse(hn::Eq(z2, hn::Zero(d)), hn::Set(d, kInfinity), value);
}

/// frDielectric for cosI in [-1, 1].
template <class D, class V = hn::Vec<D>>
HWY_INLINE V FrDielectric(D d, V cosI, V eta) {
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    cosI = hn::Min(hn::Max(cosI, hn::Neg(one)), one);
    const auto inside = hn::Lt(cosI, zero);
    const V e = hn::IfThenElse(inside, hn::Div(one, eta), eta);
    const V c = hn::Abs(cosI);
    const V sin2T = hn::Div(hn::Sub(one, hn::Mul(c, c)), hn::Mul(e, e));
    const V cosT = hn::Sqrt(hn::Max(zero, hn::Sub(one, sin2T)));
    const V rParallel = hn::Div(hn::Sub(hn::Mul(e, c), cosT), hn::Add(hn::Mul(e, c), cosT));
    const V rPerp = hn::Div(hn::Sub(c, hn::Mul(e, cosT)), hn::Add(c, hn::Mul(e, cosT)));
    const V r =
        hn::Div(hn::Add(hn::Mul(rParallel, rParallel), hn::Mul(rPerp, rPerp)), hn::Set(d, 2.0f));
    return hn::IfThenElse(hn::Ge(sin2T, one), one, r);
}

/// frConductor's channel with index eta + i k (cosI taken by absolute value, at most 1).
template <class D, class V = hn::Vec<D>>
HWY_INLINE V FrConductor(D d, V cosI, V eta, V k) {
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    cosI = hn::Min(hn::Abs(cosI), one);
    const V cos2 = hn::Mul(cosI, cosI), sin2 = hn::Sub(one, cos2);
    const V eta2 = hn::Mul(eta, eta), k2 = hn::Mul(k, k);
    const V t0 = hn::Sub(hn::Sub(eta2, k2), sin2);
    const V a2PlusB2 = hn::Sqrt(
        hn::Max(zero, hn::Add(hn::Mul(t0, t0), hn::Mul(hn::Mul(hn::Set(d, 4.0f), eta2), k2))));
    const V t1 = hn::Add(a2PlusB2, cos2);
    const V a = hn::Sqrt(hn::Max(zero, hn::Mul(hn::Set(d, 0.5f), hn::Add(a2PlusB2, t0))));
    const V t2 = hn::Mul(hn::Mul(hn::Set(d, 2.0f), cosI), a);
    const V rs = hn::Div(hn::Sub(t1, t2), hn::Add(t1, t2));
    const V t3 = hn::Add(hn::Mul(cos2, a2PlusB2), hn::Mul(sin2, sin2));
    const V t4 = hn::Mul(t2, sin2);
    const V rp = hn::Div(hn::Mul(rs, hn::Sub(t3, t4)), hn::Add(t3, t4));
    return hn::Min(hn::Max(hn::Mul(hn::Set(d, 0.5f), hn::Add(rp, rs)), zero), one);
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#endif  // VISCACHE_SCENE_LOBE_LANES_INL_H_
