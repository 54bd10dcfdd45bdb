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

#include "viscache/cache/half_lanes-inl.h"
#include "viscache/cache/texel.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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
