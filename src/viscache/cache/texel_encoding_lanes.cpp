// encodeTexels in Highway vectors, compiled once per target (foreach_target.h re-includes
// this file): a chunk of map rays' distances rounded to halves and their normals encoded
// octahedrally, with the scalar conversions' operations (Imath::half's rounding to nearest
// even, encodeOctahedral's order) so that both give the same bits. The map renderer's own
// time was mostly these two, one texel at a time. Texels past the last whole vector, and
// distances that are no number, go through the scalar conversions.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/texel_encoding_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "viscache/cache/texel.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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

void EncodeTexels(const float* distance, const float* nx, const float* ny, const float* nz,
                  size_t count, uint16_t* halfBits, uint16_t* normal0, uint16_t* normal1) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), minusOne = hn::Set(d, -1.0f);
    const auto halfOne = hn::Set(d, 0.5f), scale = hn::Set(d, 65535.0f);
    alignas(64) int32_t lanes[hn::MaxLanes(di)];
    auto store16 = [&](hn::Vec<decltype(di)> v, uint16_t* out) {
        hn::Store(v, di, lanes);
        for (size_t j = 0; j < N; ++j) out[j] = uint16_t(lanes[j]);
    };
    const size_t whole = count / N * N;
    for (size_t k = 0; k < whole; k += N) {
        const auto t = hn::LoadU(d, distance + k);
        store16(HalfBitsNearest(d, di, t), halfBits + k);
        if (!nx) continue;
        const auto x = hn::LoadU(d, nx + k), y = hn::LoadU(d, ny + k), z = hn::LoadU(d, nz + k);
        const auto s = hn::Add(hn::Add(hn::Abs(x), hn::Abs(y)), hn::Abs(z));
        auto px = hn::Div(x, s), py = hn::Div(y, s);
        // The lower hemisphere folds over the diagonals (encodeOctahedral).
        const auto signX = hn::IfThenElse(hn::Ge(px, zero), one, minusOne);
        const auto signY = hn::IfThenElse(hn::Ge(py, zero), one, minusOne);
        const auto ox = hn::Mul(hn::Sub(one, hn::Abs(py)), signX);
        const auto oy = hn::Mul(hn::Sub(one, hn::Abs(px)), signY);
        const auto lower = hn::Lt(z, zero);
        px = hn::IfThenElse(lower, ox, px);
        py = hn::IfThenElse(lower, oy, py);
        auto code = [&](hn::Vec<decltype(d)> v) {
            const auto unit = hn::Min(hn::Max(hn::Add(hn::Mul(v, halfOne), halfOne), zero), one);
            return hn::ConvertTo(di, hn::Add(hn::Mul(unit, scale), halfOne));
        };
        store16(code(px), normal0 + k);
        store16(code(py), normal1 + k);
    }
    for (size_t k = 0; k < count; ++k) {
        // The tail, and any distance that is no number (the lanes assume numbers).
        if (k >= whole || distance[k] != distance[k]) {
            halfBits[k] = Imath::half(distance[k]).bits();
            if (!nx || k < whole) continue;
            uint16_t code[2];
            encodeOctahedral(Vec3(nx[k], ny[k], nz[k]), code);
            normal0[k] = code[0];
            normal1[k] = code[1];
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(EncodeTexels);

void encodeTexels(const float* distance, const float* nx, const float* ny, const float* nz,
                  size_t count, uint16_t* halfBits, uint16_t* normal0, uint16_t* normal1) {
    HWY_DYNAMIC_DISPATCH(EncodeTexels)(distance, nx, ny, nz, count, halfBits, normal0, normal1);
}

}  // namespace viscache
#endif
