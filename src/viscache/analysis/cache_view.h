#pragma once
// Pictures of the visibility cache over the camera's image (the paper's Figures 4 and 5, and
// `viscache view`'s overlays): each pixel coloured by the record nearest to what it sees (the
// records' Voronoi cells on the surfaces) with the records as dots, and one record's
// paraboloid distance map.

#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// What the camera ray through each pixel's centre hit.
struct PrimaryHits {
    int width = 0, height = 0;
    std::vector<Vec3> points;      ///< row by row
    std::vector<float> distances;  ///< from the camera; kInfinity where the ray escaped
};

/// Traces one ray per pixel centre of `camera`'s image (in parallel).
PrimaryHits tracePrimaryHits(const EmbreeScene& accel, const PerspectiveCamera& camera);

/// What a record overlay colours the records by.
enum class RecordValue {
    kImportance,  ///< gamma (SPEC 5), by rank: the lowest record 0, the highest 1
    kUtility,     ///< mu = u / max u, as sqrt(mu) (utility is heavy-tailed)
};

/// An RGBA image (8 bits a channel, row by row) of `hits`' size: each pixel that hit takes
/// the colour of the value of its nearest record, and each record in view is a white dot;
/// alpha is 0 where the ray escaped. Gamma must be current (updateImportance).
std::vector<uint8_t> recordOverlay(const VisibilityCache& cache, const PrimaryHits& hits,
                                   const PerspectiveCamera& camera, RecordValue value);

/// The distance map of record `slot` as an R x R RGBA image: near is bright, far dark (log
/// scale over the map's range), texels that saw nothing blue, outside the disc transparent.
std::vector<uint8_t> distanceMapImage(const VisibilityCache& cache, uint32_t slot);

/// A perceptual colour ramp (viridis, after matplotlib's) for t in [0, 1].
Vec3 colourRamp(float t);

}  // namespace viscache
