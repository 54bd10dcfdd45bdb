// Paraboloid map lookups in Highway lanes: MapLayout::nearestTexel for a vector of local
// directions, with the scalar code's operations in the same order (callers that must match
// scalar results bit for bit compile without FMA contraction).
// Per-target code: include it after hwy/foreach_target.h and hwy/highway.h, as Highway's
// -inl.h headers are (the guard toggles once per target).
#if defined(VISCACHE_CACHE_PARABOLOID_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VISCACHE_CACHE_PARABOLOID_LANES_INL_H_
#undef VISCACHE_CACHE_PARABOLOID_LANES_INL_H_
#else
#define VISCACHE_CACHE_PARABOLOID_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include "viscache/cache/map_layout.h"

HWY_BEFORE_NAMESPACE();
namespace viscache {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// The texel (ix, iy) of the map of `layout` that MapLayout::nearestTexel picks for each
/// lane's local unit direction (lx, ly, lz): texelOf, then ix held to its row's stored
/// texels. `stored` is false in lanes whose row stores no texel (ix is then meaningless);
/// lanes below the horizon (lz < 0) are the caller's to leave out.
template <class D, class DI>
HWY_INLINE void NearestTexel(D d, DI di, const MapLayout& layout, hn::Vec<D> lx, hn::Vec<D> ly,
                             hn::Vec<D> lz, hn::Vec<DI>& ix, hn::Vec<DI>& iy,
                             hn::Mask<D>& stored) {
    static_assert(sizeof(MapLayout::Row) == 3 * sizeof(int32_t));
    const auto* rows = reinterpret_cast<const int32_t*>(&layout.row(0));
    const int R = layout.resolution();
    const auto one = hn::Set(d, 1.0f);
    const auto s = hn::Div(one, hn::Add(one, lz));
    const auto u = hn::Mul(lx, s), v = hn::Mul(ly, s);
    const auto scale = hn::Set(d, float(R));
    ix = hn::ConvertTo(di, hn::Mul(hn::Mul(hn::Add(u, one), hn::Set(d, 0.5f)), scale));
    iy = hn::ConvertTo(di, hn::Mul(hn::Mul(hn::Add(v, one), hn::Set(d, 0.5f)), scale));
    ix = hn::Min(hn::Max(ix, hn::Zero(di)), hn::Set(di, R - 1));
    iy = hn::Min(hn::Max(iy, hn::Zero(di)), hn::Set(di, R - 1));
    const auto rowIndex = hn::Mul(iy, hn::Set(di, 3));
    const auto begin = hn::GatherIndex(di, rows, rowIndex);
    const auto end = hn::GatherIndex(di, rows, hn::Add(rowIndex, hn::Set(di, 1)));
    stored = hn::RebindMask(d, hn::Gt(end, begin));
    ix = hn::Min(hn::Max(ix, begin), hn::Sub(end, hn::Set(di, 1)));
}

}  // namespace HWY_NAMESPACE
}  // namespace viscache
HWY_AFTER_NAMESPACE();

#endif
