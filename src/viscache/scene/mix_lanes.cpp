// Compiled once per Highway target (foreach_target.h re-includes this file), without fused
// multiply-adds (CMakeLists.txt), as the scalar lobes are. Only opaque mixes have a
// signature, so every lane that counts has wo.z > 0 and wi.z > 0: no lobe mirrors its
// directions (withUpperWo), and the rest are masked to zero as LobeMix::rejects does. (The
// scalar lobes' own sameHemisphere test, wo.z * wi.z > 0, also fails where that product
// underflows, both below about 1e-19; the lanes then give the lobe's value, not zero.)
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/scene/mix_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
// After highway.h, once per target: sine and cosine in lanes.
#include <hwy/contrib/math/math-inl.h>

#include "viscache/scene/fresnel.h"
#include "viscache/scene/lobe_lanes-inl.h"
#include "viscache/scene/mix_lanes.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace {
namespace hn = hwy::HWY_NAMESPACE;
// At most a batch's width, whatever the target's vectors hold.
using D = hn::CappedTag<float, kMixLanes>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

/// A lobe's value (three channels) and density at the lanes of one vector.
struct LobeValue {
    V f[3];
    V pdf;
};

/// The directions of one vector's lanes and what several lobes derive from them.
struct Directions {
    V ox, oy, oz, ix, iy, iz;
    M hasHalf;       // o + i is not zero
    V wx, wy, wz;    // the half vector, normalised (where hasHalf)
    V cosIm, cosOm;  // dot(i, wm), dot(o, wm)
};

HWY_INLINE V Load(D d, const float* p, size_t k) { return hn::LoadU(d, p + k); }

/// TrowbridgeReitz::visibleD(o, wm) / (4 cosOm) where cosOm > 0, else 0: the density of a
/// reflection sampled from the visible normals.
HWY_INLINE V VisibleReflectionPdf(D d, const Directions& w, V ndf, V ax, V ay) {
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const V g1 = hn::Div(one, hn::Add(one, GgxLambda(d, w.ox, w.oy, w.oz, ax, ay)));
    const V visible = hn::Mul(hn::Mul(hn::Div(g1, w.oz), ndf), hn::Max(zero, w.cosOm));
    const V value = hn::Div(visible, hn::Mul(hn::Set(d, 4.0f), w.cosOm));
    return hn::IfThenElseZero(hn::And(w.hasHalf, hn::Gt(w.cosOm, zero)), value);
}

HWY_INLINE V CosinePdf(D d, V z) {
    return hn::Mul(hn::Max(hn::Zero(d), hn::Abs(z)), hn::Set(d, kInvPi));
}

HWY_INLINE LobeValue Lambert(D d, const LobeLanes& p, const Directions& w, size_t k) {
    LobeValue v;
    for (int c = 0; c < 3; ++c) v.f[c] = hn::Mul(Load(d, p.r[c], k), hn::Set(d, kInvPi));
    v.pdf = CosinePdf(d, w.iz);
    return v;
}

HWY_INLINE LobeValue OrenNayar(D d, const LobeLanes& p, const Directions& w, size_t k) {
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d), tiny = hn::Set(d, 1e-4f);
    const V cosI = hn::Abs(w.iz), cosO = hn::Abs(w.oz);
    const V sinI = hn::Sqrt(hn::Max(zero, hn::Sub(one, hn::Mul(cosI, cosI))));
    const V sinO = hn::Sqrt(hn::Max(zero, hn::Sub(one, hn::Mul(cosO, cosO))));
    const M off = hn::And(hn::Gt(sinI, tiny), hn::Gt(sinO, tiny));
    const V cosPhiI = hn::Div(w.ix, sinI), sinPhiI = hn::Div(w.iy, sinI);
    const V cosPhiO = hn::Div(w.ox, sinO), sinPhiO = hn::Div(w.oy, sinO);
    const V maxCos = hn::IfThenElseZero(
        off, hn::Max(zero, hn::Add(hn::Mul(cosPhiI, cosPhiO), hn::Mul(sinPhiI, sinPhiO))));
    const M iSteeper = hn::Gt(cosI, cosO);
    const V sinAlpha = hn::IfThenElse(iSteeper, sinO, sinI);
    const V tanBeta = hn::IfThenElse(iSteeper, hn::Div(sinI, cosI),
                                     hn::IfThenElseZero(hn::Gt(cosO, zero), hn::Div(sinO, cosO)));
    const V term = hn::Mul(hn::Mul(hn::Mul(Load(d, p.b, k), maxCos), sinAlpha), tanBeta);
    const V s = hn::Mul(hn::Set(d, kInvPi), hn::Add(Load(d, p.a, k), term));
    LobeValue v;
    for (int c = 0; c < 3; ++c) v.f[c] = hn::Mul(Load(d, p.r[c], k), s);
    v.pdf = CosinePdf(d, w.iz);
    return v;
}

HWY_INLINE LobeValue FresnelBlend(D d, const LobeLanes& p, const Directions& w, size_t k) {
    const V one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f);
    const V ax = Load(d, p.alphaX, k), ay = Load(d, p.alphaY, k);
    const V fade = hn::Mul(hn::Sub(one, SchlickWeight(d, hn::Mul(half, w.iz))),
                           hn::Sub(one, SchlickWeight(d, hn::Mul(half, w.oz))));
    const V diffuseScale = hn::Mul(hn::Set(d, 28.0f / (23.0f * kPi)), fade);
    const V ndf = GgxD(d, w.wx, w.wy, w.wz, ax, ay);
    const V sw = SchlickWeight(d, w.cosIm);
    const V den = hn::Mul(hn::Mul(hn::Set(d, 4.0f), hn::Abs(w.cosIm)), hn::Max(w.iz, w.oz));
    const V specularScale = hn::Div(ndf, den);
    LobeValue v;
    for (int c = 0; c < 3; ++c) {
        const V rd = Load(d, p.r[c], k), rs = Load(d, p.s[c], k);
        const V diffuse = hn::Mul(hn::Mul(rd, hn::Sub(one, rs)), diffuseScale);
        const V schlick = hn::Add(rs, hn::Mul(hn::Sub(one, rs), sw));
        v.f[c] =
            hn::IfThenElse(w.hasHalf, hn::Add(diffuse, hn::Mul(schlick, specularScale)), diffuse);
    }
    const V specularPdf = VisibleReflectionPdf(d, w, ndf, ax, ay);
    v.pdf = hn::Mul(half, hn::Add(CosinePdf(d, w.iz), specularPdf));
    // Without a half vector the scalar pdf adds nothing to the cosine part: p + 0 is p.
    return v;
}

HWY_INLINE LobeValue Microfacet(D d, const LobeLanes& p, Fresnel::Kind fresnel, const Directions& w,
                                size_t k) {
    const V one = hn::Set(d, 1.0f);
    const V ax = Load(d, p.alphaX, k), ay = Load(d, p.alphaY, k);
    const V ndf = GgxD(d, w.wx, w.wy, w.wz, ax, ay);
    const V g = hn::Div(one, hn::Add(hn::Add(one, GgxLambda(d, w.ox, w.oy, w.oz, ax, ay)),
                                     GgxLambda(d, w.ix, w.iy, w.iz, ax, ay)));
    const V s = hn::Div(hn::Mul(ndf, g), hn::Mul(hn::Mul(hn::Set(d, 4.0f), w.oz), w.iz));
    LobeValue v;
    V dielectric = one;
    if (fresnel == Fresnel::Kind::Dielectric)
        dielectric = FrDielectric(d, w.cosIm, Load(d, p.eta, k));
    for (int c = 0; c < 3; ++c) {
        V f = dielectric;
        if (fresnel == Fresnel::Kind::Conductor)
            f = FrConductor(d, w.cosIm, Load(d, p.s[c], k), Load(d, p.k[c], k));
        v.f[c] = hn::IfThenElseZero(w.hasHalf, hn::Mul(hn::Mul(Load(d, p.r[c], k), f), s));
    }
    v.pdf = VisibleReflectionPdf(d, w, ndf, ax, ay);
    return v;
}

HWY_INLINE Directions LoadDirections(D d, const MixLanes& m, size_t k) {
    Directions w;
    w.ox = Load(d, m.wo[0], k);
    w.oy = Load(d, m.wo[1], k);
    w.oz = Load(d, m.wo[2], k);
    w.ix = Load(d, m.wi[0], k);
    w.iy = Load(d, m.wi[1], k);
    w.iz = Load(d, m.wi[2], k);
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const V mx = hn::Add(w.ox, w.ix), my = hn::Add(w.oy, w.iy), mz = hn::Add(w.oz, w.iz);
    const V len2 = hn::Add(hn::Add(hn::Mul(mx, mx), hn::Mul(my, my)), hn::Mul(mz, mz));
    w.hasHalf = hn::Gt(len2, zero);
    const V inv = hn::Div(one, hn::Sqrt(hn::IfThenElse(w.hasHalf, len2, one)));
    w.wx = hn::Mul(mx, inv);
    w.wy = hn::Mul(my, inv);
    w.wz = hn::Mul(mz, inv);
    w.cosIm = hn::Add(hn::Add(hn::Mul(w.ix, w.wx), hn::Mul(w.iy, w.wy)), hn::Mul(w.iz, w.wz));
    w.cosOm = hn::Add(hn::Add(hn::Mul(w.ox, w.wx), hn::Mul(w.oy, w.wy)), hn::Mul(w.oz, w.wz));
    return w;
}

}  // namespace

void EvalMixLanes(const MixLanes& m, float* fr, float* fg, float* fb, float* pdfOut) {
    const D d;
    const int lobes = signatureLobeCount(m.signature);
    float* out[3] = {fr, fg, fb};
    for (size_t k = 0; k < size_t(kMixLanes); k += hn::Lanes(d)) {
        const Directions w = LoadDirections(d, m, k);
        V f[3] = {hn::Zero(d), hn::Zero(d), hn::Zero(d)};
        V p = hn::Zero(d);
        for (int j = 0; j < lobes; ++j) {
            const uint32_t code = signatureKind(m.signature, j);
            const LobeLanes& params = m.lobes[j];
            LobeValue v;
            switch (LaneLobe(code & 7u)) {
                case LaneLobe::kLambert:
                    v = Lambert(d, params, w, k);
                    break;
                case LaneLobe::kOrenNayar:
                    v = OrenNayar(d, params, w, k);
                    break;
                case LaneLobe::kFresnelBlend:
                    v = FresnelBlend(d, params, w, k);
                    break;
                case LaneLobe::kMicrofacet:
                    v = Microfacet(d, params, Fresnel::Kind(code >> 3), w, k);
                    break;
                default:
                    continue;  // a delta lobe: no value, no density
            }
            for (int c = 0; c < 3; ++c) f[c] = hn::Add(f[c], v.f[c]);
            p = hn::Add(p, hn::Mul(Load(d, m.weight[j], k), v.pdf));
        }
        const V zero = hn::Zero(d), total = Load(d, m.totalWeight, k);
        const M keep = hn::And(hn::Gt(w.oz, zero), hn::Gt(w.iz, zero));
        for (int c = 0; c < 3; ++c) hn::StoreU(hn::IfThenElseZero(keep, f[c]), d, out[c] + k);
        const M hasPdf = hn::And(keep, hn::Gt(total, zero));
        hn::StoreU(hn::IfThenElseZero(hasPdf, hn::Div(p, total)), d, pdfOut + k);
    }
}

namespace {

/// sampleCosineHemisphere: a concentric disk point (Shirley-Chiu) lifted onto the hemisphere.
HWY_INLINE void CosineDirections(D d, const DirectionLanes& in, size_t k, V* x, V* y, V* z) {
    const V one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), zero = hn::Zero(d);
    const V quarterPi = hn::Set(d, kPi / 4);
    const V ox = hn::Sub(hn::Mul(two, Load(d, in.u[0], k)), one);
    const V oy = hn::Sub(hn::Mul(two, Load(d, in.u[1], k)), one);
    const M xMajor = hn::Gt(hn::Abs(ox), hn::Abs(oy));
    const V r = hn::IfThenElse(xMajor, ox, oy);
    const V theta =
        hn::IfThenElse(xMajor, hn::Mul(quarterPi, hn::Div(oy, ox)),
                       hn::Sub(hn::Set(d, kPi / 2), hn::Mul(quarterPi, hn::Div(ox, oy))));
    const M centre = hn::And(hn::Eq(ox, zero), hn::Eq(oy, zero));
    *x = hn::IfThenZeroElse(centre, hn::Mul(r, hn::Cos(d, theta)));
    *y = hn::IfThenZeroElse(centre, hn::Mul(r, hn::Sin(d, theta)));
    *z = hn::Sqrt(hn::Max(zero, hn::Sub(hn::Sub(one, hn::Mul(*x, *x)), hn::Mul(*y, *y))));
}

/// The reflection of wo about a normal drawn from GGX's visible normals (Heitz 2018).
HWY_INLINE void VisibleDirections(D d, const DirectionLanes& in, size_t k, V* x, V* y, V* z) {
    const V one = hn::Set(d, 1.0f), zero = hn::Zero(d), half = hn::Set(d, 0.5f);
    const V ax = Load(d, in.alphaX, k), ay = Load(d, in.alphaY, k);
    const V ox = Load(d, in.wo[0], k), oy = Load(d, in.wo[1], k), oz = Load(d, in.wo[2], k);
    // The view stretched to where the distribution is the unit hemisphere.
    V vx = hn::Mul(ax, ox), vy = hn::Mul(ay, oy), vz = oz;
    const V vInv =
        hn::Div(one, hn::Sqrt(hn::Add(hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy)), hn::Mul(vz, vz))));
    vx = hn::Mul(vx, vInv);
    vy = hn::Mul(vy, vInv);
    vz = hn::Mul(vz, vInv);
    const V lenSq = hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy));
    const M tilted = hn::Gt(lenSq, zero);
    const V tInv = hn::Div(one, hn::Sqrt(hn::IfThenElse(tilted, lenSq, one)));
    const V t1x = hn::IfThenElse(tilted, hn::Mul(hn::Neg(vy), tInv), one);
    const V t1y = hn::IfThenElseZero(tilted, hn::Mul(vx, tInv));
    // t2 = cross(v, t1) with t1.z = 0.
    const V t2x = hn::Sub(hn::Mul(vy, zero), hn::Mul(vz, t1y));
    const V t2y = hn::Sub(hn::Mul(vz, t1x), hn::Mul(vx, zero));
    const V t2z = hn::Sub(hn::Mul(vx, t1y), hn::Mul(vy, t1x));
    const V r = hn::Sqrt(Load(d, in.u[0], k));
    const V phi = hn::Mul(hn::Set(d, 2 * kPi), Load(d, in.u[1], k));
    const V p1 = hn::Mul(r, hn::Cos(d, phi));
    V p2 = hn::Mul(r, hn::Sin(d, phi));
    const V s = hn::Mul(half, hn::Add(one, vz));
    const V p1c = hn::Sqrt(hn::Max(zero, hn::Sub(one, hn::Mul(p1, p1))));
    p2 = hn::Add(hn::Mul(hn::Sub(one, s), p1c), hn::Mul(s, p2));
    const V nz0 = hn::Sqrt(hn::Max(zero, hn::Sub(hn::Sub(one, hn::Mul(p1, p1)), hn::Mul(p2, p2))));
    const V nx = hn::Add(hn::Add(hn::Mul(t1x, p1), hn::Mul(t2x, p2)), hn::Mul(vx, nz0));
    const V ny = hn::Add(hn::Add(hn::Mul(t1y, p1), hn::Mul(t2y, p2)), hn::Mul(vy, nz0));
    const V nz = hn::Add(hn::Add(hn::Mul(zero, p1), hn::Mul(t2z, p2)), hn::Mul(vz, nz0));
    // Unstretched: the microfacet normal, then the reflection of wo about it.
    V mx = hn::Mul(ax, nx), my = hn::Mul(ay, ny), mz = hn::Max(hn::Set(d, 1e-6f), nz);
    const V mInv =
        hn::Div(one, hn::Sqrt(hn::Add(hn::Add(hn::Mul(mx, mx), hn::Mul(my, my)), hn::Mul(mz, mz))));
    mx = hn::Mul(mx, mInv);
    my = hn::Mul(my, mInv);
    mz = hn::Mul(mz, mInv);
    const V twoCos = hn::Mul(hn::Set(d, 2.0f),
                             hn::Add(hn::Add(hn::Mul(ox, mx), hn::Mul(oy, my)), hn::Mul(oz, mz)));
    *x = hn::Add(hn::Neg(ox), hn::Mul(mx, twoCos));
    *y = hn::Add(hn::Neg(oy), hn::Mul(my, twoCos));
    *z = hn::Add(hn::Neg(oz), hn::Mul(mz, twoCos));
}

}  // namespace

void SampleDirectionLanes(LaneDirection kind, const DirectionLanes& in, float* wix, float* wiy,
                          float* wiz, float* valid) {
    const D d;
    for (size_t k = 0; k < size_t(kMixLanes); k += hn::Lanes(d)) {
        V x, y, z;
        if (kind == LaneDirection::kCosine)
            CosineDirections(d, in, k, &x, &y, &z);
        else
            VisibleDirections(d, in, k, &x, &y, &z);
        hn::StoreU(x, d, wix + k);
        hn::StoreU(y, d, wiy + k);
        hn::StoreU(z, d, wiz + k);
        hn::StoreU(hn::IfThenElseZero(hn::Gt(z, hn::Zero(d)), hn::Set(d, 1.0f)), d, valid + k);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(EvalMixLanes);
HWY_EXPORT(SampleDirectionLanes);

void sampleDirectionLanes(LaneDirection kind, const DirectionLanes& in, float* wix, float* wiy,
                          float* wiz, float* valid) {
    HWY_DYNAMIC_DISPATCH(SampleDirectionLanes)(kind, in, wix, wiy, wiz, valid);
}

void evalMixLanes(const MixLanes& mixes, float* fr, float* fg, float* fb, float* pdf) {
    HWY_DYNAMIC_DISPATCH(EvalMixLanes)(mixes, fr, fg, fb, pdf);
}

}  // namespace viscache
#endif
