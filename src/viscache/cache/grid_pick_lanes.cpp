// pickLanes in Highway vectors, compiled once per target (foreach_target.h re-includes this
// file). Each lane is one query: its candidates' offsets and normals are gathered from its
// list as 32-bit words and unpacked, then w, the ranks, the hemisphere and plane tests and
// the choice by the running sum of w follow RecordGrid::laneWeights and pick operation by
// operation.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/grid_pick_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <bit>
#include <cstddef>

#include "viscache/cache/grid_pick_lanes.h"

#ifndef VISCACHE_GRID_PICK_LANES_ONCE
#define VISCACHE_GRID_PICK_LANES_ONCE
namespace viscache::detail {

// A CandidateList as 32-bit words: where the offsets and normals start.
inline constexpr int kListWords = int(sizeof(CandidateList) / 4);
inline constexpr int kOffsetWord = int(offsetof(CandidateList, offset) / 4);
inline constexpr int kNormalWord = int(offsetof(CandidateList, normal) / 4);
static_assert(offsetof(CandidateList, offset) % 4 == 0 && offsetof(CandidateList, normal) % 4 == 0);
static_assert(kGridCandidates == 4, "two offsets per word, four normals per word");
static_assert(kNormalWord - kOffsetWord == 6, "three axes of four 16-bit offsets");
static_assert(std::endian::native == std::endian::little,
              "the candidates' halves and bytes are unpacked from words by shifts");

}  // namespace viscache::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

static_assert(GridPickBatch::kLanePadding % HWY_LANES(float) == 0,
              "a padded batch is whole vectors of this target");

/// One vector of queries: pick's arguments and the words of their lists that hold the
/// candidates' offsets (kOffsetWords) and normals (kNormalWords), each gathered once.
template <class D>
struct PickQueryLanes {
    static constexpr int kOffsetWords = 6, kNormalWords = 3;
    hn::Vec<hn::RebindToSigned<D>> offsets[kOffsetWords], normals[kNormalWords];
    hn::Vec<D> ox, oy, oz, nx, ny, nz, dx, dy, dz;
};

/// A candidate's w, hemisphere test and whether the query point is in front of its plane
/// (by pick's slope), for each lane's query.
template <class D>
struct WeightAndSide {
    hn::Vec<D> w, faces;
    hn::Mask<D> inFront;
};

/// Candidate k of each lane's list: offset[a][k] is the low (k even) or high half of the
/// list's word kOffsetWord + 2a + k / 2, normal[a][k] byte k of word kNormalWord + a,
/// sign-extended by shifts; then w as RecordGrid::laneWeights forms it and pick's
/// hemisphere and plane tests, in their order.
template <int k, class D>
HWY_INLINE WeightAndSide<D> Candidate(D d, const PickQueryLanes<D>& q, hn::Vec<D> step,
                                      hn::Vec<D> invScale, hn::Vec<D> behindSlope) {
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), unit = hn::Set(d, 1.0f / 127.0f);
    auto offset = [&](int a) {
        const auto w = q.offsets[2 * a + k / 2];
        return hn::ConvertTo(
            d, k % 2 == 0 ? hn::ShiftRight<16>(hn::ShiftLeft<16>(w)) : hn::ShiftRight<16>(w));
    };
    auto normal = [&](int a) {
        const auto w = q.normals[a];
        return hn::Mul(hn::ConvertTo(d, hn::ShiftRight<24>(hn::ShiftLeft<24 - 8 * k>(w))), unit);
    };
    const auto cx = hn::Add(q.ox, hn::Mul(offset(0), step));
    const auto cy = hn::Add(q.oy, hn::Mul(offset(1), step));
    const auto cz = hn::Add(q.oz, hn::Mul(offset(2), step));
    const auto mx = normal(0), my = normal(1), mz = normal(2);
    auto dot = [](auto ax, auto ay, auto az, auto bx, auto by, auto bz) {
        return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
    };
    const auto dist = hn::Sqrt(dot(cx, cy, cz, cx, cy, cz));
    auto c = dot(mx, my, mz, q.nx, q.ny, q.nz);
    c = hn::IfThenElse(hn::Gt(c, zero), c, zero);
    const auto c2 = hn::Mul(c, c);
    const auto signedAlong = dot(cx, cy, cz, q.nx, q.ny, q.nz);
    const auto along = hn::IfThenElse(hn::Lt(signedAlong, zero), hn::Neg(signedAlong), signedAlong);
    const auto apart = hn::Gt(hn::Mul(dist, invScale), hn::Set(d, 1e-6f));
    const auto num = hn::Sub(dist, hn::IfThenElse(hn::Lt(along, dist), along, dist));
    const auto den = hn::Mul(dist, hn::Add(one, hn::Mul(dist, invScale)));
    const auto factors = hn::IfThenElse(apart, hn::Div(num, hn::IfThenElse(apart, den, one)), one);
    const auto behind = dot(cx, cy, cz, mx, my, mz);
    return {hn::Mul(hn::Mul(c2, c2), factors), dot(mx, my, mz, q.dx, q.dy, q.dz),
            hn::Le(behind, hn::Mul(dist, behindSlope))};
}

/// e_k: w_k where candidate k is among the kPicked highest (ties in list order, as
/// laneRanks ranks them), faces the direction, has the query point in front of its plane
/// and has w > 0; zero elsewhere.
template <class D>
HWY_INLINE void KeptWeights(D d, const WeightAndSide<D>* c, hn::Vec<D>* e) {
    const hn::RebindToSigned<D> di;
    for (int k = 0; k < kGridCandidates; ++k) {
        auto above = hn::Zero(di);
        for (int j = 0; j < kGridCandidates; ++j) {
            if (j == k) continue;
            const auto ranksAbove = j < k ? hn::Ge(c[j].w, c[k].w) : hn::Gt(c[j].w, c[k].w);
            above = hn::Sub(above, hn::VecFromMask(di, hn::RebindMask(di, ranksAbove)));
        }
        const auto ranked = hn::RebindMask(d, hn::Lt(above, hn::Set(di, RecordGrid::kPicked)));
        const auto keep =
            hn::And(hn::And(ranked, c[k].inFront),
                    hn::And(hn::Ge(c[k].faces, hn::Zero(d)), hn::Gt(c[k].w, hn::Zero(d))));
        e[k] = hn::IfThenElseZero(keep, c[k].w);
    }
}

/// The candidate whose interval of the running sum of e holds u * total: the last kept one
/// starting at or below it (-1 where the total is not positive). The sums as pick adds
/// them: {0, e0, e1 + e0, (e2 + e1) + e0}.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> Choice(D d, const hn::Vec<D>* e, hn::Vec<D> u) {
    const hn::RebindToSigned<D> di;
    const auto zero = hn::Zero(d);
    const hn::Vec<D> before[kGridCandidates] = {zero, e[0], hn::Add(e[1], e[0]),
                                                hn::Add(hn::Add(e[2], e[1]), e[0])};
    const auto total = hn::Add(before[3], e[3]);
    const auto scaled = hn::Mul(u, total);
    const auto target = hn::IfThenElse(hn::Gt(scaled, zero), scaled, zero);
    auto chosen = hn::Zero(di);
    for (int k = 1; k < kGridCandidates; ++k) {
        const auto holds = hn::And(hn::Gt(e[k], zero), hn::Le(before[k], target));
        chosen = hn::IfThenElse(hn::RebindMask(di, holds), hn::Set(di, k), chosen);
    }
    return hn::IfThenElse(hn::RebindMask(di, hn::Gt(total, zero)), chosen, hn::Set(di, -1));
}

void PickLanes(const CandidateList* lists, const GridPickBatch& b, float stepValue,
               float invScaleValue, float behindSlopeValue, int32_t* chosen) {
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const int32_t* words = reinterpret_cast<const int32_t*>(lists);
    const auto step = hn::Set(d, stepValue), invScale = hn::Set(d, invScaleValue);
    const auto behindSlope = hn::Set(d, behindSlopeValue);
    // Whole vectors only: the caller pads the batch (GridPickBatch::kLanePadding).
    for (size_t i = 0; i + N <= size_t(b.count); i += N) {
        using D = hn::ScalableTag<float>;
        PickQueryLanes<D> q;
        const auto list = hn::Mul(hn::Load(di, b.list + i), hn::Set(di, detail::kListWords));
        auto gather = [&](int word) {
            return hn::GatherIndex(di, words, hn::Add(list, hn::Set(di, word)));
        };
        for (int w = 0; w < PickQueryLanes<D>::kOffsetWords; ++w)
            q.offsets[w] = gather(detail::kOffsetWord + w);
        for (int w = 0; w < PickQueryLanes<D>::kNormalWords; ++w)
            q.normals[w] = gather(detail::kNormalWord + w);
        q.ox = hn::Load(d, b.ox + i);
        q.oy = hn::Load(d, b.oy + i);
        q.oz = hn::Load(d, b.oz + i);
        q.nx = hn::Load(d, b.nx + i);
        q.ny = hn::Load(d, b.ny + i);
        q.nz = hn::Load(d, b.nz + i);
        q.dx = hn::Load(d, b.dx + i);
        q.dy = hn::Load(d, b.dy + i);
        q.dz = hn::Load(d, b.dz + i);
        const WeightAndSide<D> c[kGridCandidates] = {
            Candidate<0>(d, q, step, invScale, behindSlope),
            Candidate<1>(d, q, step, invScale, behindSlope),
            Candidate<2>(d, q, step, invScale, behindSlope),
            Candidate<3>(d, q, step, invScale, behindSlope)};
        hn::Vec<D> e[kGridCandidates];
        KeptWeights(d, c, e);
        hn::StoreU(Choice(d, e, hn::Load(d, b.u + i)), di, chosen + i);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(PickLanes);

void pickLanes(const CandidateList* lists, const GridPickBatch& batch, float step, float invScale,
               float behindSlope, int32_t* chosen) {
    HWY_DYNAMIC_DISPATCH(PickLanes)(lists, batch, step, invScale, behindSlope, chosen);
}

}  // namespace viscache
#endif
