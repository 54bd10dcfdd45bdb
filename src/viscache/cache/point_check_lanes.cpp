// pointChecksBatch in Highway vectors, compiled once per target (foreach_target.h re-includes
// this file): each lane projects one ray point into its own record's map (the record's
// position and frame come with the point), finds the nearest stored texel as
// MapLayout::nearestTexel does (the rows' extents gathered) and the half-float bits the
// point's distance must reach, with pointChecks' operations in the same order. Points past
// the last whole vector are checked one by one (pointCheck).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/point_check_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "viscache/cache/half_lanes-inl.h"
#include "viscache/cache/paraboloid_lanes-inl.h"
#include "viscache/cache/query.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void PointChecksBatch(const MapLayout& layout, const PointCheckBatch& b, uint32_t* entry,
                      uint16_t* bits, uint8_t* valid) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    const auto side = hn::Set(di, layout.paddedSide());
    alignas(64) int32_t laneEntry[hn::MaxLanes(di)], laneBits[hn::MaxLanes(di)],
        laneValid[hn::MaxLanes(di)];
    const size_t whole = size_t(b.count) / N * N;
    for (size_t k = 0; k < whole; k += N) {
        const auto ox = hn::Sub(hn::LoadU(d, b.x + k), hn::LoadU(d, b.px + k));
        const auto oy = hn::Sub(hn::LoadU(d, b.y + k), hn::LoadU(d, b.py + k));
        const auto oz = hn::Sub(hn::LoadU(d, b.z + k), hn::LoadU(d, b.pz + k));
        const auto dist =
            hn::Sqrt(hn::Add(hn::Add(hn::Mul(ox, ox), hn::Mul(oy, oy)), hn::Mul(oz, oz)));
        const auto inv = hn::Div(one, dist);
        const auto vx = hn::Mul(ox, inv), vy = hn::Mul(oy, inv), vz = hn::Mul(oz, inv);
        auto dot3 = [&](const float* ax, const float* ay, const float* az) {
            return hn::Add(hn::Add(hn::Mul(vx, hn::LoadU(d, ax + k)), hn::Mul(vy, hn::LoadU(d, ay + k))),
                           hn::Mul(vz, hn::LoadU(d, az + k)));
        };
        const auto lx = dot3(b.tx, b.ty, b.tz), ly = dot3(b.bx, b.by, b.bz),
                   lz = dot3(b.nx, b.ny, b.nz);
        hn::Vec<decltype(di)> ix, iy;
        hn::Mask<decltype(d)> stored;
        NearestTexel(d, di, layout, lx, ly, lz, ix, iy, stored);
        auto ok = hn::And(hn::Gt(dist, zero), hn::Not(hn::Lt(lz, zero)));
        ok = hn::And(ok, stored);
        const auto e = hn::Add(hn::Mul(hn::Add(iy, hn::Set(di, 1)), side), hn::Add(ix, hn::Set(di, 1)));
        const auto h = HalfBitsAtMost(d, di, hn::Mul(dist, hn::Set(d, 1.0f - kDepthBias)));
        hn::Store(e, di, laneEntry);
        hn::Store(h, di, laneBits);
        hn::Store(hn::VecFromMask(di, hn::RebindMask(di, ok)), di, laneValid);
        for (size_t j = 0; j < N; ++j) {
            entry[k + j] = uint32_t(laneEntry[j]);
            bits[k + j] = uint16_t(laneBits[j]);
            valid[k + j] = laneValid[j] != 0;
        }
    }
    for (size_t k = whole; k < size_t(b.count); ++k) {
        const Frame frame(Vec3(b.tx[k], b.ty[k], b.tz[k]), Vec3(b.bx[k], b.by[k], b.bz[k]),
                          Vec3(b.nx[k], b.ny[k], b.nz[k]));
        PointCheck check{};
        valid[k] = pointCheck(layout, Vec3(b.px[k], b.py[k], b.pz[k]), frame,
                              Vec3(b.x[k], b.y[k], b.z[k]), &check);
        entry[k] = check.entry;
        bits[k] = check.bits;
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(PointChecksBatch);

void pointChecksBatch(const MapLayout& layout, const PointCheckBatch& points, uint32_t* entry,
                      uint16_t* bits, uint8_t* valid) {
    HWY_DYNAMIC_DISPATCH(PointChecksBatch)(layout, points, entry, bits, valid);
}

}  // namespace viscache
#endif
