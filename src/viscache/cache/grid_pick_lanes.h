#pragma once
// The arithmetic of RecordGrid::pick for many queries at once, in vector lanes as wide as
// the CPU has (grid_pick_lanes.cpp): one lane per query, the candidates of its list as four
// vectors, so that their ranking and the choice by w are lane-wise comparisons.

#include <cstdint>

#include "viscache/cache/record_grid.h"

namespace viscache {

/// Queries of pickLanes as structure of arrays. `count` must be a multiple of kLanePadding
/// (the caller repeats a query to get there), which every target's vector length divides
/// (each target's kernel asserts it), as it divides kMax.
struct GridPickBatch {
    static constexpr int kMax = 64;
    static constexpr int kLanePadding = 16;
    alignas(64) int32_t list[kMax];                  ///< index of the query's CandidateList
    alignas(64) float ox[kMax], oy[kMax], oz[kMax];  ///< cell centre minus the query point
    alignas(64) float nx[kMax], ny[kMax], nz[kMax];  ///< the query's normal
    alignas(64) float dx[kMax], dy[kMax], dz[kMax];  ///< its direction
    alignas(64) float u[kMax];                       ///< its random number
    int count = 0;
};

/// For each query of `batch` (count a multiple of kLanePadding) the candidate
/// (0..kGridCandidates-1) of its list that
/// RecordGrid::pick chooses, or -1 where pick returns false; `step` is the list offsets'
/// unit, `invScale` 1 / the cache's scale and `behindSlope` pick's. The same operations in
/// the same order as pick, so the same choices bit for bit.
void pickLanes(const CandidateList* lists, const GridPickBatch& batch, float step,
               float invScale, float behindSlope, int32_t* chosen);

}  // namespace viscache
