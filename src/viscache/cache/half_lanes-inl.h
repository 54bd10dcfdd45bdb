// The half-float distances of cache maps in Highway lanes: the scalar conversions of
// cache/texel.h (halfBitsAtMost, Imath::half's rounding, distanceValue, and a cheaper form of
// the last for halves that are never NaN) for int32 lanes that hold 16-bit halves.
// Per-target code: include it after hwy/foreach_target.h and hwy/highway.h, as Highway's
// -inl.h headers are (the guard toggles once per target).
#if defined(VISCACHE_CACHE_HALF_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISCACHE_CACHE_HALF_LANES_INL_H_
#undef VISCACHE_CACHE_HALF_LANES_INL_H_
#else
#define VISCACHE_CACHE_HALF_LANES_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// halfBitsAtMost in lanes (as int32 lanes holding 16-bit values).
template <class D, class DI>
HWY_INLINE hn::Vec<DI> HalfBitsAtMost(D d, DI di, hn::Vec<D> t) {
    const auto bits = hn::BitCast(di, t);
    const auto e = hn::Sub(hn::ShiftRight<23>(bits), hn::Set(di, 127 - 15));
    auto h = hn::Or(hn::ShiftLeft<10>(e), hn::And(hn::ShiftRight<13>(bits), hn::Set(di, 0x3ff)));
    h = hn::IfThenElse(hn::Gt(e, hn::Set(di, 30)), hn::Set(di, 0x7c00), h);
    const auto keep = hn::And(hn::RebindMask(di, hn::Gt(t, hn::Zero(d))), hn::Gt(e, hn::Zero(di)));
    return hn::IfThenElseZero(keep, h);
}

/// The half nearest a non-negative float (ties to even; +inf past the largest half), as
/// int32 lanes holding the 16 bits.
template <class D, class DI>
HWY_INLINE hn::Vec<DI> HalfBitsNearest(D d, DI di, hn::Vec<D> f) {
    const auto bits = hn::BitCast(di, f);
    const auto exponent = hn::ShiftRight<23>(bits);  // sign clear: non-negative
    // Normal halves (f >= 2^-14): the rebiased exponent and the top 10 mantissa bits, plus
    // one where the 13 bits dropped are more than half, or exactly half and the kept value is
    // odd. A carry out of the mantissa moves the exponent on, up to infinity's bits.
    const auto kept = hn::ShiftRight<13>(hn::Sub(bits, hn::Set(di, 112 << 23)));
    const auto dropped = hn::And(bits, hn::Set(di, 0x1fff));
    const auto half = hn::Set(di, 0x1000);
    const auto up = hn::Or(hn::Gt(dropped, half),
                           hn::And(hn::Eq(dropped, half),
                                   hn::Eq(hn::And(kept, hn::Set(di, 1)), hn::Set(di, 1))));
    const auto normal = hn::Add(kept, hn::IfThenElseZero(up, hn::Set(di, 1)));
    // Subnormal halves: f in units of 2^-24, rounded to the nearest integer, ties to even
    // (exact: scaling by a power of two).
    const auto subnormal = hn::ConvertTo(di, hn::Round(hn::Mul(f, hn::Set(d, 0x1p24f))));
    auto h = hn::IfThenElse(hn::Lt(exponent, hn::Set(di, 113)), subnormal, normal);
    // 65520 and above, infinity included, round to infinity.
    return hn::IfThenElse(hn::Gt(h, hn::Set(di, 0x7c00)), hn::Set(di, 0x7c00), h);
}

/// distanceValue in lanes, from int32 lanes holding a half's bits (sign clear: distances).
template <class D, class DI>
HWY_INLINE hn::Vec<D> DistanceValue(D d, DI di, hn::Vec<DI> h) {
    const auto exponent = hn::And(h, hn::Set(di, 0x7c00));
    const auto mantissa = hn::And(h, hn::Set(di, 0x3ff));
    // Normal halves: exponent and mantissa shifted into place, the exponent rebiased.
    const auto normal =
        hn::BitCast(d, hn::Add(hn::ShiftLeft<13>(h), hn::Set(di, (127 - 15) << 23)));
    // Subnormals (and zero): mantissa * 2^-24, exact as the scalar renormalisation.
    const auto subnormal = hn::Mul(hn::ConvertTo(d, mantissa), hn::Set(d, 0x1p-24f));
    const auto infinite = hn::BitCast(d, hn::Set(di, 0x7f800000));
    const auto nan = hn::BitCast(d, hn::Set(di, 0x7fc00000));
    auto value =
        hn::IfThenElse(hn::RebindMask(d, hn::Eq(exponent, hn::Zero(di))), subnormal, normal);
    const auto allOnes = hn::RebindMask(d, hn::Eq(exponent, hn::Set(di, 0x7c00)));
    const auto isInf = hn::RebindMask(d, hn::Eq(h, hn::Set(di, 0x7c00)));
    value = hn::IfThenElse(allOnes, hn::IfThenElse(isInf, infinite, nan), value);
    return value;
}

/// DistanceValue for halves that are never NaN (sign clear; a padded map's empty entries,
/// kNoDistanceBits, come out meaningless: the caller drops them) in three operations where
/// DistanceValue takes a dozen: shifted into a float's place, the half's exponent bias is
/// off by 2^112 for normal and subnormal halves alike (the latter float denormals, read as
/// 0 where denormals are zero: under 6e-5, nearer than any occluder the maps resolve), and
/// infinity is selected apart.
template <class D, class DI>
HWY_INLINE hn::Vec<D> StoredDistance(D d, DI di, hn::Vec<DI> bits) {
    const auto value = hn::Mul(hn::BitCast(d, hn::ShiftLeft<13>(bits)), hn::Set(d, 0x1p112f));
    return hn::IfThenElse(hn::RebindMask(d, hn::Eq(bits, hn::Set(di, 0x7c00))),
                          hn::Set(d, HUGE_VALF), value);
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#endif
