#pragma once
// Visibility queries answered by the cache (SPEC 7): a record near one endpoint looks up the
// distance towards the other endpoint in its map and compares it with the true distance.

#include <cstdint>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Depth comparison tolerance, relative to the distance: a constant part for the half-float
/// distances and texel quantisation, and a part growing towards the map's rim, where texels
/// see surfaces at grazing angles (a shadow map's slope bias).
inline constexpr float kDepthBias = 0.02f;
inline constexpr float kRimDepthBias = 0.06f;

/// Whether record `slot` sees `target`: 1 visible, 0 occluded, -1 if its map does not
/// capture the direction.
int recordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target);

/// Records used by one query and how they answered.
struct CachedVisibility {
    float visibility = -1.0f;  ///< w-weighted mean of the answers in [0, 1]; -1: no record captures
    int records = 0;           ///< records that answered
};

/// Visibility between `covered` (a point with normal `coveredN` near which the cache has
/// records: a VPL, or a path vertex) and `other`: the w-weighted average over the 3 records
/// with the highest w to `covered`; a record whose map does not capture the direction
/// weighs 0.
CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other);

}  // namespace viscache
