// pickLanes in Highway vectors, compiled once per target (foreach_target.h re-includes this
// file). Each lane is one query: its candidates' offsets and normals are gathered from its
// list as 32-bit words and unpacked, then w, the ranks, the hemisphere test and the choice
// by the running sum of w follow RecordGrid::laneWeights and pick operation by operation.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "viscache/cache/grid_pick_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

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

}  // namespace viscache::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class D>
struct Candidates {
    hn::Vec<D> w[kGridCandidates], faces[kGridCandidates];
};

/// w and the hemisphere test of candidate k of each lane's list.
template <int k, class D, class DI>
void CandidateWeight(D d, DI di, const int32_t* words, hn::Vec<DI> list, hn::Vec<D> ox,
                     hn::Vec<D> oy, hn::Vec<D> oz, hn::Vec<D> nx, hn::Vec<D> ny, hn::Vec<D> nz,
                     hn::Vec<D> dx, hn::Vec<D> dy, hn::Vec<D> dz, hn::Vec<D> step,
                     hn::Vec<D> invScale, Candidates<D>& out) {
    using detail::kNormalWord;
    using detail::kOffsetWord;
    const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f), unit = hn::Set(d, 1.0f / 127.0f);
    // offset[a][k]: the low (k even) or high half of word kOffsetWord + 2a + k / 2;
    // normal[a][k]: byte k of word kNormalWord + a. Sign-extended by shifts.
    auto offset = [&](int a) {
        const auto word = hn::GatherIndex(di, words, hn::Add(list, hn::Set(di, kOffsetWord + 2 * a + k / 2)));
        const auto v = k % 2 == 0 ? hn::ShiftRight<16>(hn::ShiftLeft<16>(word)) : hn::ShiftRight<16>(word);
        return hn::ConvertTo(d, v);
    };
    auto normal = [&](int a) {
        const auto word = hn::GatherIndex(di, words, hn::Add(list, hn::Set(di, kNormalWord + a)));
        return hn::ConvertTo(d, hn::ShiftRight<24>(hn::ShiftLeft<24 - 8 * k>(word)));
    };
    // RecordGrid::laneWeights, in its order.
    const auto cx = hn::Add(ox, hn::Mul(offset(0), step));
    const auto cy = hn::Add(oy, hn::Mul(offset(1), step));
    const auto cz = hn::Add(oz, hn::Mul(offset(2), step));
    const auto mx = hn::Mul(normal(0), unit), my = hn::Mul(normal(1), unit),
               mz = hn::Mul(normal(2), unit);
    const auto dist = hn::Sqrt(hn::Add(hn::Add(hn::Mul(cx, cx), hn::Mul(cy, cy)), hn::Mul(cz, cz)));
    auto c = hn::Add(hn::Add(hn::Mul(mx, nx), hn::Mul(my, ny)), hn::Mul(mz, nz));
    c = hn::IfThenElse(hn::Gt(c, zero), c, zero);
    const auto c2 = hn::Mul(c, c);
    const auto signedAlong = hn::Add(hn::Add(hn::Mul(cx, nx), hn::Mul(cy, ny)), hn::Mul(cz, nz));
    const auto along =
        hn::IfThenElse(hn::Lt(signedAlong, zero), hn::Neg(signedAlong), signedAlong);
    const auto apart = hn::Gt(hn::Mul(dist, invScale), hn::Set(d, 1e-6f));
    const auto num = hn::Sub(dist, hn::IfThenElse(hn::Lt(along, dist), along, dist));
    const auto den = hn::Mul(dist, hn::Add(one, hn::Mul(dist, invScale)));
    const auto factors = hn::IfThenElse(apart, hn::Div(num, hn::IfThenElse(apart, den, one)), one);
    out.w[k] = hn::Mul(hn::Mul(c2, c2), factors);
    // RecordGrid::pick's hemisphere test.
    out.faces[k] = hn::Add(hn::Add(hn::Mul(mx, dx), hn::Mul(my, dy)), hn::Mul(mz, dz));
}

void PickLanes(const CandidateList* lists, const GridPickBatch& b, float stepValue,
               float invScaleValue, int32_t* chosen) {
    hn::ScalableTag<float> d;
    hn::RebindToSigned<decltype(d)> di;
    const size_t N = hn::Lanes(d);
    const int32_t* words = reinterpret_cast<const int32_t*>(lists);
    const auto zero = hn::Zero(d), step = hn::Set(d, stepValue), invScale = hn::Set(d, invScaleValue);
    for (size_t q = 0; q < size_t(b.count); q += N) {
        const auto list = hn::Mul(hn::Load(di, b.list + q), hn::Set(di, detail::kListWords));
        const auto ox = hn::Load(d, b.ox + q), oy = hn::Load(d, b.oy + q), oz = hn::Load(d, b.oz + q);
        const auto nx = hn::Load(d, b.nx + q), ny = hn::Load(d, b.ny + q), nz = hn::Load(d, b.nz + q);
        const auto dx = hn::Load(d, b.dx + q), dy = hn::Load(d, b.dy + q), dz = hn::Load(d, b.dz + q);
        Candidates<decltype(d)> c;
        CandidateWeight<0>(d, di, words, list, ox, oy, oz, nx, ny, nz, dx, dy, dz, step, invScale, c);
        CandidateWeight<1>(d, di, words, list, ox, oy, oz, nx, ny, nz, dx, dy, dz, step, invScale, c);
        CandidateWeight<2>(d, di, words, list, ox, oy, oz, nx, ny, nz, dx, dy, dz, step, invScale, c);
        CandidateWeight<3>(d, di, words, list, ox, oy, oz, nx, ny, nz, dx, dy, dz, step, invScale, c);
        // e_k: w_k where candidate k ranks among the kPicked highest (ties in list order),
        // faces dir and has w > 0; as laneRanks counts, a candidate is out when kPicked
        // others rank above it.
        hn::Vec<decltype(d)> e[kGridCandidates];
        for (int k = 0; k < kGridCandidates; ++k) {
            auto above = hn::Zero(di);
            for (int j = 0; j < kGridCandidates; ++j) {
                if (j == k) continue;
                const auto ranksAbove = j < k ? hn::Ge(c.w[j], c.w[k]) : hn::Gt(c.w[j], c.w[k]);
                above = hn::Sub(above, hn::VecFromMask(di, hn::RebindMask(di, ranksAbove)));
            }
            const auto keep = hn::And(hn::RebindMask(d, hn::Lt(above, hn::Set(di, RecordGrid::kPicked))),
                                      hn::And(hn::Ge(c.faces[k], zero), hn::Gt(c.w[k], zero)));
            e[k] = hn::IfThenElseZero(keep, c.w[k]);
        }
        // The running sums as pick adds them: {0, e0, e1 + e0, (e2 + e1) + e0}.
        const auto before1 = e[0], before2 = hn::Add(e[1], e[0]);
        const auto before3 = hn::Add(hn::Add(e[2], e[1]), e[0]);
        const auto total = hn::Add(before3, e[3]);
        const auto scaled = hn::Mul(hn::Load(d, b.u + q), total);
        const auto target = hn::IfThenElse(hn::Gt(scaled, zero), scaled, zero);
        // The last kept candidate whose interval starts at or below the target.
        auto pick = hn::Set(di, 0);
        auto holds = [&](hn::Vec<decltype(d)> ek, hn::Vec<decltype(d)> before) {
            return hn::RebindMask(di, hn::And(hn::Gt(ek, zero), hn::Le(before, target)));
        };
        pick = hn::IfThenElse(holds(e[1], before1), hn::Set(di, 1), pick);
        pick = hn::IfThenElse(holds(e[2], before2), hn::Set(di, 2), pick);
        pick = hn::IfThenElse(holds(e[3], before3), hn::Set(di, 3), pick);
        pick = hn::IfThenElse(hn::RebindMask(di, hn::Gt(total, zero)), pick, hn::Set(di, -1));
        hn::Store(pick, di, chosen + q);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace viscache {

HWY_EXPORT(PickLanes);

void pickLanes(const CandidateList* lists, const GridPickBatch& batch, float step,
               float invScale, int32_t* chosen) {
    HWY_DYNAMIC_DISPATCH(PickLanes)(lists, batch, step, invScale, chosen);
}

}  // namespace viscache
#endif
