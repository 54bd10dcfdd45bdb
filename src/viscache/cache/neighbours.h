#pragma once
// The neighbour weight w of SPEC 4 (the paper's Appendix A, after Clarberg and
// Akenine-Moeller 2008) and the neighbour graph built from it.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Exponent of the orientation factor max(0, n.n')^k (an integer: w is in the renderer's
/// inner loop, and repeated multiplication is far cheaper than pow).
inline constexpr int kOrientationExponent = 4;

namespace detail {

/// The three factors of w for an offset `offset` = p' - p at distance d (> 0).
inline float weightFactors(Vec3 offset, float d, Vec3 n, Vec3 nOther, float invScale) {
    float c = std::max(0.0f, dot(n, nOther));
    float orientation = 1.0f;
    for (int i = 0; i < kOrientationExponent; ++i) orientation *= c;
    float spatial = 1.0f / (1.0f + d * invScale);
    float surfaceOffset = 1.0f - std::min(1.0f, std::abs(dot(n, offset)) / std::max(d, 1e-30f));
    return orientation * spatial * surfaceOffset;
}

}  // namespace detail

/// Weight w of a record (or query point) at p' with normal n' seen from p with normal n:
/// orientation max(0, n.n')^4, spatial 1 / (1 + d / s), surface offset 1 - |n . v| with
/// v = (p' - p) / d. Each factor is in [0, 1]; w = 0 at d = 0 (a point and itself) and for
/// opposite orientations. `scale` is s (VisibilityCache::scale()).
inline float neighbourWeight(Vec3 p, Vec3 n, Vec3 pOther, Vec3 nOther, float scale) {
    Vec3 offset = pOther - p;
    float d = length(offset);
    return d > 0.0f ? detail::weightFactors(offset, d, n, nOther, 1.0f / scale) : 0.0f;
}

/// Weight of a record for a query point (p, n): w, except that a record at p itself (where w
/// is 0 by definition, for linking) is the best possible stand-in: its orientation factor.
/// `invScale` is 1 / s. Written without branches on the data, so loops over candidates
/// vectorise.
inline float queryWeight(Vec3 p, Vec3 n, Vec3 recordP, Vec3 recordN, float invScale) {
    Vec3 offset = recordP - p;
    float d = length(offset);
    bool coincident = d * invScale <= 1e-6f;
    // At the record itself the offset is 0: spatial and surface-offset factors are then 1.
    return detail::weightFactors(coincident ? Vec3() : offset, coincident ? 0.0f : d, n, recordN,
                                 invScale);
}

/// Inserts (w, id) into the `k` highest weights held in weights[0, count), highest first;
/// returns the new count. Zero and negative weights are never kept.
template <typename Id>
size_t insertByWeight(float w, Id id, size_t count, size_t k, float* weights, Id* ids) {
    if (!(w > 0.0f)) return count;
    size_t pos = count < k ? count++ : k;
    if (pos == k) {
        if (w <= weights[k - 1]) return count;
        pos = k - 1;
    }
    while (pos > 0 && weights[pos - 1] < w) {
        weights[pos] = weights[pos - 1];
        ids[pos] = ids[pos - 1];
        --pos;
    }
    weights[pos] = w;
    ids[pos] = id;
    return count;
}

/// Recomputes the K neighbour links of record `slot`: the K highest positive weights among
/// its config().neighbourCandidates spatially nearest live records.
void linkNeighbours(VisibilityCache& cache, uint32_t slot);

/// Up to `k` live records with the highest queryWeight for a point (p, n), highest first,
/// leaving out `exclude`. Returns how many were found (weight 0 is never returned).
size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k, uint32_t* slots,
                       float* weights, uint32_t exclude = kInvalidId);

}  // namespace viscache
