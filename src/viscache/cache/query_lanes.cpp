// mapSeesBatch in Highway vectors, compiled once per target (foreach_target.h re-includes
// this file). Each lane projects its target into the map, computes its 2x2 thresholds and
// gathers its 2x2 texels from the padded distance map: two 32-bit gathers, each two
// neighbouring halves of a row. Lanes whose texels are all outside the disc (the very rim)
// are answered one by one afterwards, as are targets past the last whole vector.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/query_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "viscache/cache/half_lanes-inl.h"
#include "viscache/cache/query.h"

#ifndef VISCACHE_QUERY_LANES_ONCE
#define VISCACHE_QUERY_LANES_ONCE
namespace viscache::detail {

/// What a lane stores where the rim needs the scalar answer.
inline constexpr float kRimLane = -2.0f;

/// mapSeesBatch for target k alone, with the batch's arithmetic (also the tail's).
inline float mapSeesOne(const MapLayout& layout, DistanceMap map, Vec3 origin, const Frame& frame,
                        const TargetBatch& targets, int k) {
    const int R = layout.resolution();
    const float halfR = 0.5f * float(R);
    auto maxf = [](float a, float b) { return a > b ? a : b; };
    auto minf = [](float a, float b) { return a < b ? a : b; };
    const float ox = targets.x[k] - origin.x, oy = targets.y[k] - origin.y,
                oz = targets.z[k] - origin.z;
    const float dist = std::sqrt(ox * ox + oy * oy + oz * oz);
    if (!(dist > 0.0f)) return 1.0f;
    const float inv = 1.0f / maxf(dist, 1e-30f);
    const float lx = (ox * frame.t.x + oy * frame.t.y + oz * frame.t.z) * inv;
    const float ly = (ox * frame.b.x + oy * frame.b.y + oz * frame.b.z) * inv;
    const float lz = (ox * frame.n.x + oy * frame.n.y + oz * frame.n.z) * inv;
    if (lz < 0.0f) return -1.0f;
    const float s = 1.0f / (1.0f + maxf(lz, 0.0f));
    const float u = lx * s, v = ly * s;
    const float fx = minf(maxf((u + 1.0f) * halfR - 0.5f, -0.5f), 2.0f * halfR);
    const float fy = minf(maxf((v + 1.0f) * halfR - 0.5f, -0.5f), 2.0f * halfR);
    const int x0 = int(fx + 1.0f) - 1, y0 = int(fy + 1.0f) - 1;
    const Vec3 normal(targets.nx[k], targets.ny[k], targets.nz[k]);
    const ReceiverPlane plane{frame.toLocal(normal),
                              normal.x * ox + normal.y * oy + normal.z * oz, dist,
                              nearestPlaneReach(dist, lz, R), R};
    float visible = 0.0f, total = 0.0f;
    filterTexels(map, x0, y0, fx - float(x0), fy - float(y0), plane, &visible, &total);
    if (total > 0.0f) return visible / total;
    return rimAnswer(layout, map, Vec3(lx, ly, lz), plane);
}

}  // namespace viscache::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// A vector of targets as a map sees them: their offsets from its origin, distances, the
/// z of their directions in the map's frame, and their map coordinates (u, v).
template <class D>
struct LaneTargets {
    hn::Vec<D> ox, oy, oz, dist, lz, u, v;
};

template <class D>
HWY_INLINE LaneTargets<D> ProjectTargets(D d, Vec3 origin, const Frame& frame,
                                         const TargetBatch& targets, size_t k) {
    const auto one = hn::Set(d, 1.0f);
    LaneTargets<D> t;
    t.ox = hn::Sub(hn::LoadU(d, targets.x + k), hn::Set(d, origin.x));
    t.oy = hn::Sub(hn::LoadU(d, targets.y + k), hn::Set(d, origin.y));
    t.oz = hn::Sub(hn::LoadU(d, targets.z + k), hn::Set(d, origin.z));
    t.dist = hn::Sqrt(
        hn::Add(hn::Add(hn::Mul(t.ox, t.ox), hn::Mul(t.oy, t.oy)), hn::Mul(t.oz, t.oz)));
    const auto inv = hn::Div(one, hn::Max(t.dist, hn::Set(d, 1e-30f)));
    auto local = [&](Vec3 a) {
        const auto dot = hn::Add(hn::Mul(t.ox, hn::Set(d, a.x)), hn::Mul(t.oy, hn::Set(d, a.y)));
        return hn::Mul(hn::Add(dot, hn::Mul(t.oz, hn::Set(d, a.z))), inv);
    };
    t.lz = local(frame.n);
    const auto s = hn::Div(one, hn::Add(one, hn::Max(t.lz, hn::Zero(d))));
    t.u = hn::Mul(local(frame.t), s);
    t.v = hn::Mul(local(frame.b), s);
    return t;
}

/// The targets' detail::ReceiverPlane in lanes (the normal in the map's frame).
template <class D>
struct LanePlanes {
    hn::Vec<D> nx, ny, nz, height, dist, nearest;
};

template <class D>
HWY_INLINE LanePlanes<D> TargetPlanes(D d, const Frame& frame, const TargetBatch& targets,
                                      size_t k, const LaneTargets<D>& t, int R) {
    const auto one = hn::Set(d, 1.0f);
    const auto nx = hn::LoadU(d, targets.nx + k), ny = hn::LoadU(d, targets.ny + k),
               nz = hn::LoadU(d, targets.nz + k);
    auto dotNormal = [&](Vec3 a) {
        return hn::Add(hn::Add(hn::Mul(nx, hn::Set(d, a.x)), hn::Mul(ny, hn::Set(d, a.y))),
                       hn::Mul(nz, hn::Set(d, a.z)));
    };
    LanePlanes<D> p;
    p.nx = dotNormal(frame.t), p.ny = dotNormal(frame.b), p.nz = dotNormal(frame.n);
    p.height = hn::Add(hn::Add(hn::Mul(t.ox, nx), hn::Mul(t.oy, ny)), hn::Mul(t.oz, nz));
    p.dist = t.dist;
    // detail::nearestPlaneReach
    const auto texelAngle = hn::Mul(hn::Set(d, 2.0f / float(R)), hn::Add(one, t.lz));
    p.nearest = hn::Mul(t.dist, hn::Sub(one, hn::Mul(hn::Set(d, kMaxSlope), texelAngle)));
    return p;
}

/// detail::ReceiverPlane in lanes for the texels whose centres are at map coordinates
/// (uc, vc), with their half distances in the low 16 bits of `bits`: whether each sees
/// its target.
template <class D, class DI>
HWY_INLINE hn::Mask<D> ReceiverPlaneSees(D d, DI di, hn::Vec<DI> bits, hn::Vec<D> uc,
                                         hn::Vec<D> vc, const LanePlanes<D>& p) {
    const auto one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f);
    const auto r2 = hn::Add(hn::Mul(uc, uc), hn::Mul(vc, vc));
    const auto along =
        hn::Add(hn::Add(hn::Mul(hn::Mul(two, uc), p.nx), hn::Mul(hn::Mul(two, vc), p.ny)),
                hn::Mul(hn::Sub(one, r2), p.nz));
    const auto num = hn::Mul(p.height, hn::Add(one, r2));
    const auto absAlong = hn::Abs(along), absNum = hn::Abs(num);
    const auto nearer = hn::And(hn::Gt(hn::Mul(num, along), hn::Zero(d)),
                                hn::Lt(absNum, hn::Mul(p.dist, absAlong)));
    const auto reachTimesAlong = hn::Max(absNum, hn::Mul(p.nearest, absAlong));
    const auto stored = StoredDistance(d, di, bits);
    return hn::Ge(hn::Mul(stored, hn::IfThenElse(nearer, absAlong, one)),
                  hn::Mul(hn::IfThenElse(nearer, reachTimesAlong, p.dist),
                          hn::Set(d, 1.0f - kDepthBias)));
}

/// The 2x2 filter's sums from one gathered pair of halves (texels x0 and x0 + 1 of a row),
/// `sees0` and `sees1` whether each sees its target.
template <class D, class DI>
HWY_INLINE void FilterPair(D d, DI di, hn::Vec<DI> lo, hn::Vec<DI> hi, hn::Mask<D> sees0,
                           hn::Mask<D> sees1, hn::Vec<D> w0, hn::Vec<D> w1, hn::Vec<D>& visible,
                           hn::Vec<D>& total) {
    const auto none = hn::Set(di, kNoDistanceBits);
    const auto stored0 = hn::RebindMask(d, hn::Ne(lo, none));
    const auto stored1 = hn::RebindMask(d, hn::Ne(hi, none));
    total = hn::Add(hn::Add(total, hn::IfThenElseZero(stored0, w0)),
                    hn::IfThenElseZero(stored1, w1));
    visible = hn::Add(hn::Add(visible, hn::IfThenElseZero(hn::And(stored0, sees0), w0)),
                      hn::IfThenElseZero(hn::And(stored1, sees1), w1));
}

/// Where map coordinate u falls among the texel centres, R / 2 = halfR: clamped to
/// [-0.5, R] (the padded map's border).
template <class D>
HWY_INLINE hn::Vec<D> TexelPosition(D d, hn::Vec<D> u, float halfR) {
    const auto f = hn::Sub(hn::Mul(hn::Add(u, hn::Set(d, 1.0f)), hn::Set(d, halfR)),
                           hn::Set(d, 0.5f));
    return hn::Min(hn::Max(f, hn::Set(d, -0.5f)), hn::Set(d, 2.0f * halfR));
}

/// The plane test's 2x2 filter in lanes: the seen fraction of the stored texels' weight,
/// kRimLane where none is stored. `base` and `side`: the padded map's halves as int32 and
/// its row length in halves.
template <class D, class DI>
HWY_INLINE hn::Vec<D> FilterPlaneTest(D d, DI di, const int32_t* base, int side, int R,
                                      const LaneTargets<D>& t, const LanePlanes<D>& planes) {
    const auto one = hn::Set(d, 1.0f), zero = hn::Zero(d);
    const float halfR = 0.5f * float(R);
    const auto fx = TexelPosition(d, t.u, halfR), fy = TexelPosition(d, t.v, halfR);
    // fx, fy >= -0.5: truncation after +1 is floor. Clamped again as integers, so that
    // lanes that are not looked up (NaN targets among them) still gather inside the map.
    auto x0 = hn::Sub(hn::ConvertTo(di, hn::Add(fx, one)), hn::Set(di, 1));
    auto y0 = hn::Sub(hn::ConvertTo(di, hn::Add(fy, one)), hn::Set(di, 1));
    x0 = hn::Min(hn::Max(x0, hn::Set(di, -1)), hn::Set(di, R - 1));
    y0 = hn::Min(hn::Max(y0, hn::Set(di, -1)), hn::Set(di, R - 1));
    const auto tx = hn::Sub(fx, hn::ConvertTo(d, x0)), ty = hn::Sub(fy, hn::ConvertTo(d, y0));
    // Byte offsets of the halves (x0, y0) and (x0, y0 + 1); each gather reads two halves.
    const auto sideV = hn::Set(di, int32_t(side));
    const auto entry =
        hn::Add(hn::Mul(hn::Add(y0, hn::Set(di, 1)), sideV), hn::Add(x0, hn::Set(di, 1)));
    const auto row0 = hn::GatherOffset(di, base, hn::ShiftLeft<1>(entry));
    const auto row1 = hn::GatherOffset(di, base, hn::ShiftLeft<1>(hn::Add(entry, sideV)));
    // Map coordinates of the texel centres x0, x0 + 1 and y0, y0 + 1.
    const auto texelSide = hn::Set(d, 2.0f / float(R)), halfTexel = hn::Set(d, 0.5f);
    const auto uc0 = hn::Sub(hn::Mul(hn::Add(hn::ConvertTo(d, x0), halfTexel), texelSide), one);
    const auto vc0 = hn::Sub(hn::Mul(hn::Add(hn::ConvertTo(d, y0), halfTexel), texelSide), one);
    const auto uc1 = hn::Add(uc0, texelSide), vc1 = hn::Add(vc0, texelSide);
    // Each row's two halves, x0 in the low 16 bits and x0 + 1 in the high.
    const auto mask16 = hn::Set(di, 0xffff);
    const auto lo0 = hn::And(row0, mask16), hi0 = hn::And(hn::ShiftRight<16>(row0), mask16);
    const auto lo1 = hn::And(row1, mask16), hi1 = hn::And(hn::ShiftRight<16>(row1), mask16);
    auto visible = zero, total = zero;
    const auto wy0 = hn::Sub(one, ty);
    FilterPair(d, di, lo0, hi0, ReceiverPlaneSees(d, di, lo0, uc0, vc0, planes),
               ReceiverPlaneSees(d, di, hi0, uc1, vc0, planes), hn::Mul(hn::Sub(one, tx), wy0),
               hn::Mul(tx, wy0), visible, total);
    FilterPair(d, di, lo1, hi1, ReceiverPlaneSees(d, di, lo1, uc0, vc1, planes),
               ReceiverPlaneSees(d, di, hi1, uc1, vc1, planes), hn::Mul(hn::Sub(one, tx), ty),
               hn::Mul(tx, ty), visible, total);
    const auto stored = hn::Gt(total, zero);
    return hn::IfThenElse(stored, hn::Div(visible, hn::IfThenElse(stored, total, one)),
                          hn::Set(d, detail::kRimLane));
}

void MapSeesBatch(const MapLayout& layout, DistanceMap map, Vec3 origin, const Frame& frame,
                  const TargetBatch& targets, float* out) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const int R = layout.resolution();
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    const auto* base = reinterpret_cast<const int32_t*>(map.base);
    const size_t whole = size_t(targets.count) / N * N;
    bool rim = false;
    for (size_t k = 0; k < whole; k += N) {
        const auto t = ProjectTargets(d, origin, frame, targets, k);
        const auto planes = TargetPlanes(d, frame, targets, k, t, R);
        auto answer = FilterPlaneTest(d, di, base, int(map.side), R, t, planes);
        const auto behind = hn::Lt(t.lz, zero);
        rim |= !hn::AllTrue(d, hn::Or(hn::Ne(answer, hn::Set(d, detail::kRimLane)), behind));
        answer = hn::IfThenElse(behind, hn::Set(d, -1.0f), answer);
        answer = hn::IfThenElse(hn::Gt(t.dist, zero), answer, one);
        hn::StoreU(answer, d, out + k);
    }
    if (rim)
        for (size_t k = 0; k < whole; ++k)
            if (out[k] == detail::kRimLane)
                out[k] = detail::mapSeesOne(layout, map, origin, frame, targets, int(k));
    for (size_t k = whole; k < size_t(targets.count); ++k)
        out[k] = detail::mapSeesOne(layout, map, origin, frame, targets, int(k));
}

int CombineAssignedAnswers(const AssignedRecords& records,
                           const float* const sees[kAssignedRecords], const float* lit,
                           int count, float* visibility, float* utility) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), minusOne = hn::Set(d, -1.0f);
    const auto laneIndex = hn::Iota(di, 0);
    auto lost = hn::Zero(di);
    // Absent records weigh 0; any row stands in for their answers.
    const float* s[kAssignedRecords];
    float weight[kAssignedRecords];
    for (int i = 0; i < kAssignedRecords; ++i) {
        s[i] = i < records.count ? sees[i] : sees[0];
        weight[i] = i < records.count ? records.weight[i] : 0.0f;
    }
    const auto w0 = hn::Set(d, weight[0]), w1 = hn::Set(d, weight[1]), w2 = hn::Set(d, weight[2]);
    auto u0 = zero, u1 = zero, u2 = zero;
    for (size_t k = 0; k < size_t(count); k += N) {
        auto counts = hn::RebindMask(d, hn::Lt(hn::Add(laneIndex, hn::Set(di, int32_t(k))),
                                               hn::Set(di, count)));
        if (lit) counts = hn::And(counts, hn::Gt(hn::LoadU(d, lit + k), zero));
        if (records.count == 0) {
            lost = hn::Sub(lost, hn::VecFromMask(di, hn::RebindMask(di, counts)));
            hn::StoreU(minusOne, d, visibility + k);
            continue;
        }
        const auto s0 = hn::LoadU(d, s[0] + k), s1 = hn::LoadU(d, s[1] + k),
                   s2 = hn::LoadU(d, s[2] + k);
        const auto c0 = hn::IfThenZeroElse(hn::Lt(s0, zero), w0);
        const auto c1 = hn::IfThenZeroElse(hn::Lt(s1, zero), w1);
        const auto c2 = hn::IfThenZeroElse(hn::Lt(s2, zero), w2);
        const auto total = hn::Add(hn::Add(c0, c1), c2);
        const auto captured = hn::Gt(total, zero);
        const auto inv =
            hn::IfThenElseZero(captured, hn::Div(one, hn::IfThenElse(captured, total, one)));
        const auto n0 = hn::Mul(c0, inv), n1 = hn::Mul(c1, inv), n2 = hn::Mul(c2, inv);
        u0 = hn::Add(u0, hn::IfThenElseZero(counts, n0));
        u1 = hn::Add(u1, hn::IfThenElseZero(counts, n1));
        u2 = hn::Add(u2, hn::IfThenElseZero(counts, n2));
        lost = hn::Sub(lost, hn::VecFromMask(di, hn::RebindMask(di, hn::AndNot(captured, counts))));
        const auto v = hn::Add(hn::Add(hn::Mul(n0, s0), hn::Mul(n1, s1)), hn::Mul(n2, s2));
        hn::StoreU(hn::IfThenElse(captured, v, minusOne), d, visibility + k);
    }
    const float u[kAssignedRecords] = {hn::GetLane(hn::SumOfLanes(d, u0)),
                                       hn::GetLane(hn::SumOfLanes(d, u1)),
                                       hn::GetLane(hn::SumOfLanes(d, u2))};
    for (int i = 0; i < records.count; ++i) utility[i] += u[i];
    return hn::GetLane(hn::SumOfLanes(di, lost));
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(MapSeesBatch);
HWY_EXPORT(CombineAssignedAnswers);

int combineAssignedAnswers(const AssignedRecords& records,
                           const float* const sees[kAssignedRecords], const float* lit, int count,
                           float* visibility, float* utility) {
    return HWY_DYNAMIC_DISPATCH(CombineAssignedAnswers)(records, sees, lit, count, visibility,
                                                        utility);
}

void mapSeesBatch(const MapLayout& layout, DistanceMap map, Vec3 origin, const Frame& frame,
                  const TargetBatch& targets, float* out) {
    HWY_DYNAMIC_DISPATCH(MapSeesBatch)(layout, map, origin, frame, targets, out);
}

}  // namespace viscache
#endif
