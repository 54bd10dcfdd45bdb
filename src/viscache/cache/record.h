#pragma once
// One record of the visibility cache (SPEC 2): a surface point with its frame and links.

#include <array>
#include <cstdint>

#include "viscache/scene/mesh.h"
#include "viscache/util/frame.h"

namespace viscache {

/// Neighbour links per record (SPEC 2: K = 4).
inline constexpr int kNeighbourCount = 4;

/// A cache record. Its map lives in the cache's storage at the record's slot.
struct Record {
    Vec3 p;       ///< position on the surface
    Vec3 n;       ///< unit normal: the map covers the hemisphere around it
    Frame frame;  ///< local frame of the map (z = n)
    /// Slots of the K neighbours with the highest weight w (kInvalidId where fewer exist).
    std::array<uint32_t, kNeighbourCount> neighbours{kInvalidId, kInvalidId, kInvalidId, kInvalidId};
    float rho = 1.0f;    ///< visibility correlation with the neighbours (SPEC 5)
    float gamma = 0.0f;  ///< importance, as of the last refinement step
    uint32_t indexPoint = kInvalidId;  ///< id of this record's point in the spatial index
    uint32_t serial = 0;  ///< increases with every record placed: seeds per-record sampling
    bool alive = false;
};

}  // namespace viscache
