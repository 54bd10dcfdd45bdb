// detail::agreeingDirections in Highway vectors, compiled once per target (foreach_target.h
// re-includes this file): each lane takes one direction of record a, projects the point a
// sees there (or, where a sees nothing, the direction itself) into record b's map, gathers
// b's distance from its padded copy and counts the agreements as
// CorrelationEstimator::agreement does, with the same operations in the same order.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/correlation_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "viscache/cache/correlation.h"
#include "viscache/cache/half_lanes-inl.h"
#include "viscache/cache/paraboloid_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int AgreeingDirections(const VisibilityCache& cache, uint32_t b, const SeenPoints& seen) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const Record& rb = cache.record(b);
    const MapLayout& layout = cache.layout();
    const int R = layout.resolution();
    const DistanceMap map = cache.distanceMap(b);
    const auto* base = reinterpret_cast<const int32_t*>(map.base);
    const float footprint = 4.0f / float(R);

    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    const auto px = hn::Set(d, rb.p.x), py = hn::Set(d, rb.p.y), pz = hn::Set(d, rb.p.z);
    const Frame& f = rb.frame;
    const auto infinity = hn::Set(d, kInfinity);
    auto agreeing = hn::Zero(di);
    // The padding past `count` never agrees (its face normal is zero), so whole vectors do.
    for (size_t k = 0; k < seen.count; k += N) {
        const auto t = hn::LoadU(d, seen.t.data() + k);
        const auto x = hn::LoadU(d, seen.x.data() + k), y = hn::LoadU(d, seen.y.data() + k),
                   z = hn::LoadU(d, seen.z.data() + k);
        const auto escaped = hn::Eq(t, infinity);
        const auto toX = hn::Sub(x, px), toY = hn::Sub(y, py), toZ = hn::Sub(z, pz);
        const auto lenB =
            hn::Sqrt(hn::Add(hn::Add(hn::Mul(toX, toX), hn::Mul(toY, toY)), hn::Mul(toZ, toZ)));
        const auto facing = hn::Add(hn::Add(hn::Mul(hn::LoadU(d, seen.nx.data() + k), toX),
                                            hn::Mul(hn::LoadU(d, seen.ny.data() + k), toY)),
                                    hn::Mul(hn::LoadU(d, seen.nz.data() + k), toZ));
        const auto inv = hn::Div(one, lenB);
        const auto bx = hn::Mul(toX, inv), by = hn::Mul(toY, inv), bz = hn::Mul(toZ, inv);
        // b's distance towards x, or along a's direction where a sees nothing.
        const auto ux = hn::IfThenElse(escaped, hn::LoadU(d, seen.dx.data() + k), bx);
        const auto uy = hn::IfThenElse(escaped, hn::LoadU(d, seen.dy.data() + k), by);
        const auto uz = hn::IfThenElse(escaped, hn::LoadU(d, seen.dz.data() + k), bz);
        auto localDot = [&](Vec3 a) {
            return hn::Add(hn::Add(hn::Mul(ux, hn::Set(d, a.x)), hn::Mul(uy, hn::Set(d, a.y))),
                           hn::Mul(uz, hn::Set(d, a.z)));
        };
        const auto lx = localDot(f.t), ly = localDot(f.b), lz = localDot(f.n);
        hn::Vec<decltype(di)> ix, iy;
        hn::Mask<decltype(d)> stored;
        NearestTexel(d, di, layout, lx, ly, lz, ix, iy, stored);
        const auto captured = hn::AndNot(hn::Lt(lz, zero), stored);
        // Inside the disc's rows the padded copy holds every texel; empty rows read the
        // border, which is in the map too, and do not count.
        ix = hn::Max(ix, hn::Set(di, -1));
        const auto entry =
            hn::Add(hn::Mul(hn::Add(iy, hn::Set(di, 1)), hn::Set(di, int32_t(map.side))),
                    hn::Add(ix, hn::Set(di, 1)));
        const auto h =
            hn::And(hn::GatherOffset(di, base, hn::ShiftLeft<1>(entry)), hn::Set(di, 0xffff));
        const auto tB = DistanceValue(d, di, h);
        const auto bEscapes = hn::Eq(tB, infinity);
        // Both see nothing along a's direction.
        const auto bothEscape = hn::And(hn::And(escaped, captured), bEscapes);
        // b sees a's point x: in front of x's face, captured, and near x.
        const auto xBx = hn::Add(px, hn::Mul(bx, tB)), xBy = hn::Add(py, hn::Mul(by, tB)),
                   xBz = hn::Add(pz, hn::Mul(bz, tB));
        const auto ex = hn::Sub(x, xBx), ey = hn::Sub(y, xBy), ez = hn::Sub(z, xBz);
        const auto gap = hn::Add(hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), hn::Mul(ez, ez));
        const auto tau = hn::Max(hn::Mul(hn::Set(d, kCorrelationTolerance), t),
                                 hn::Mul(hn::Set(d, 2.0f * footprint), lenB));
        auto sees = hn::AndNot(escaped, hn::Gt(lenB, zero));
        sees = hn::And(sees, hn::Lt(facing, zero));
        sees = hn::And(sees, captured);
        sees = hn::AndNot(hn::Or(hn::Lt(tB, zero), bEscapes), sees);
        sees = hn::And(sees, hn::Lt(gap, hn::Mul(tau, tau)));
        const auto agrees = hn::RebindMask(di, hn::Or(bothEscape, sees));
        agreeing = hn::Sub(agreeing, hn::VecFromMask(di, agrees));
    }
    return hn::GetLane(hn::SumOfLanes(di, agreeing));
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(AgreeingDirections);

int detail::agreeingDirections(const VisibilityCache& cache, uint32_t b, const SeenPoints& seen) {
    return HWY_DYNAMIC_DISPATCH(AgreeingDirections)(cache, b, seen);
}

}  // namespace viscache
#endif
