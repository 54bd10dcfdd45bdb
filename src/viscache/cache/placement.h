#pragma once
// Where records go: the initial distribution from camera paths (paper 3.1) and the placement
// of a new record near a poorly covered one (paper 3.3, SPEC 6).

#include <cstdint>
#include <optional>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"
#include "viscache/util/rng.h"

namespace viscache {

/// The paper's constants for placing a record near record j.
struct PlacementSettings {
    float discRadius = 0.7f;   ///< disc radius, in units of d_f (distance to j's farthest neighbour)
    float maxHitDistance = 1.25f;  ///< hits farther than this (x d_f) from the disc are discarded
    float discOffset = 0.05f;  ///< the disc floats this far (x d_f) above j along n_j
    int samples = 50;          ///< disc samples per attempt
    int survivors = 10;        ///< candidates wanted per attempt
};

/// A proposed record position.
struct RecordCandidate {
    Vec3 p;
    Vec3 n;
    int attempts = 1;  ///< 1 + the number of times d_f was doubled
};

/// Proposes a record near record `j`: samples a disc parallel to j's surface, projects the
/// samples onto the geometry along -n_j, keeps those within reach and returns the one
/// farthest from existing records (smallest largest w). If 50 samples give fewer than the
/// survivors wanted, d_f doubles and the number wanted halves; nullopt when even one fails.
std::optional<RecordCandidate> placeNear(const EmbreeScene& accel, const VisibilityCache& cache,
                                         uint32_t j, Rng& rng,
                                         const PlacementSettings& settings = {});

/// Settings of the initial distribution.
struct InitialDistributionSettings {
    uint32_t count = 0;   ///< records to place (0: the cache's capacity)
    int maxBounces = 3;   ///< records are proposed at the first bounces of camera paths
    uint64_t seed = 1;
};

/// Places the initial records at the vertices of camera paths, rejecting proposals closer
/// than a rejection radius to a similarly oriented record (blue-noise-like spacing). The
/// radius starts large and shrinks whenever proposals keep being rejected, so the count is
/// reached on any scene. Maps are not rendered. Returns the number placed.
uint32_t distributeInitialRecords(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                  VisibilityCache& cache,
                                  const InitialDistributionSettings& settings);

}  // namespace viscache
