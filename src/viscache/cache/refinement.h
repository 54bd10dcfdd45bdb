#pragma once
// Building and progressively refining the cache (paper 3.1 and 3.3, SPEC 6).

#include <cstdint>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/correlation.h"
#include "viscache/cache/importance.h"
#include "viscache/cache/map_renderer.h"
#include "viscache/cache/placement.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// Wall time of each phase of one refinement step, in milliseconds (the paper's Table 1).
struct StepTimings {
    double findRecords = 0;     ///< importance of all records; lowest i, highest j
    double placeRecord = 0;     ///< disc sampling and projection near j
    double updateIndex = 0;     ///< removing i from and inserting k into the k-d tree
    double markNeighbours = 0;  ///< finding the records that linked to i
    double findNeighbours = 0;  ///< new links of k, its neighbours and the marked records
    double renderMap = 0;       ///< k's paraboloid map
    double correlation = 0;     ///< rho of every updated record
    double total() const {
        return findRecords + placeRecord + updateIndex + markNeighbours + findNeighbours +
               renderMap + correlation;
    }
};

/// What one refinement step did.
struct StepResult {
    bool placed = false;             ///< false: no candidate could be placed near j
    uint32_t removed = kInvalidId;   ///< slot freed (only when the cache was full)
    Vec3 removedAt;                  ///< where the removed record was
    uint32_t added = kInvalidId;     ///< slot of the new record
    uint32_t updated = 0;            ///< records whose links and rho were recomputed
    StepTimings timings;
    ImportanceSummary importance;    ///< gamma statistics before the step
};

/// Timings of the initial build, in seconds.
struct BuildTimings {
    double distribute = 0, renderMaps = 0, link = 0, correlation = 0;
    double total() const { return distribute + renderMaps + link + correlation; }
};

/// Owns the algorithms that act on one cache for one scene.
class CacheRefiner {
public:
    /// `accel` and `cache` must outlive the refiner.
    CacheRefiner(const EmbreeScene& accel, VisibilityCache& cache, uint64_t seed = 1,
                 const PlacementSettings& placement = {});

    /// Initial distribution from camera paths (up to `count` records, 0 = capacity), all maps,
    /// the scale s, the neighbour graph and rho.
    BuildTimings build(const PerspectiveCamera& camera, uint32_t count = 0);
    /// Recomputes scale, every link and every rho (after loading a cache, say).
    void relinkAll();

    /// One refinement step: below capacity it adds a record near the most important one;
    /// at capacity it also removes the least important record first.
    StepResult step();

    const MapRenderer& renderer() const { return m_renderer; }
    const CorrelationEstimator& correlation() const { return m_correlation; }
    /// The scale s is recomputed after this many steps (it changes slowly; computing it
    /// takes a k-NN query per record).
    static constexpr int kScaleInterval = 64;

private:
    const EmbreeScene& m_accel;
    VisibilityCache& m_cache;
    MapRenderer m_renderer;
    CorrelationEstimator m_correlation;
    PlacementSettings m_placement;
    Rng m_rng;
    int m_stepsSinceScale = 0;
};

}  // namespace viscache
