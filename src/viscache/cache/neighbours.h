#pragma once
// The neighbour weight w of SPEC 4 (the paper's Appendix A, after Clarberg and
// Akenine-Moeller 2008) and the neighbour graph built from it.

#include <cstdint>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Exponent of the orientation factor max(0, n . n')^k.
inline constexpr float kOrientationExponent = 4.0f;

/// Weight w of a record (or query point) at p' with normal n' seen from p with normal n:
/// orientation max(0, n.n')^4, spatial 1 / (1 + d / s), surface offset 1 - |n . v| with
/// v = (p' - p) / d. Each factor is in [0, 1]; w = 0 at d = 0 (a point and itself) and for
/// opposite orientations. `scale` is s (VisibilityCache::scale()).
float neighbourWeight(Vec3 p, Vec3 n, Vec3 pOther, Vec3 nOther, float scale);

/// Weight of a record for a query point (p, n): w, except that a record at p itself (where w
/// is 0 by definition, for linking) is the best possible stand-in: its orientation factor.
float queryWeight(Vec3 p, Vec3 n, Vec3 recordP, Vec3 recordN, float scale);

/// Recomputes the K neighbour links of record `slot`: the K highest positive weights among
/// its config().neighbourCandidates spatially nearest live records.
void linkNeighbours(VisibilityCache& cache, uint32_t slot);

/// Up to `k` live records with the highest queryWeight for a point (p, n), highest first,
/// leaving out `exclude`. Returns how many were found (weight 0 is never returned).
size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k, uint32_t* slots,
                       float* weights, uint32_t exclude = kInvalidId);

}  // namespace viscache
