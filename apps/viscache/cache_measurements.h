#pragma once
// The visibility cache's figures as the benches measure them: its build, its refinement steps,
// its agreement with exact rays, and its path extensions against Embree's. `bench refine`,
// `bench visibility` and `bench throughput` report one each; `bench parameters` all of them for
// one cache per record count and map resolution.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/refinement.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"

namespace viscache::cli {

/// A cache and its refiner, built from the camera's paths, with how long that took.
struct BuiltCache {
    std::unique_ptr<VisibilityCache> cache;
    std::unique_ptr<CacheRefiner> refiner;  ///< refers to `cache`
    double allocateSeconds = 0;             ///< allocating and backing the cache's storage
    double buildSeconds = 0;                ///< the whole build, the allocation included
    BuildTimings phases;
};

/// Allocates a cache for `config` and builds it (CacheRefiner::build), timed.
BuiltCache buildCacheTimed(const EmbreeScene& accel, const PerspectiveCamera& camera,
                           const CacheConfig& config, uint64_t seed);

/// `build_s` and `build_phases_s` of `built`.
nlohmann::json buildJson(const BuiltCache& built);

/// Runs `steps` refinement steps (cache/refinement_loop.h) on `built`: `steps`, `failed_placements`,
/// `step_ms_median`, `step_ms_p95`, `phases_ms`, `gamma_variance` (every 50 steps),
/// `utility_gathering_s` and `utility`.
nlohmann::json measureRefinement(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 BuiltCache& built, int steps, uint64_t seed);

/// Cached visibility between `pairs` facing camera-path vertices against Embree's exact
/// answer: `pairs`, `exact_visible_fraction`, and per query form (`both_ends`, `one_end`)
/// `agreement`, `false_occluded`, `false_visible`, `uncovered` and `mqueries_s`.
nlohmann::json measureVisibility(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 const VisibilityCache& cache, size_t pairs, uint64_t seed);

/// Path extension over `vertices` camera-path vertices: Embree's closest hit against the
/// cache's snap (checked and the paper's), march and cached light samples, each the median of
/// `repetitions` timed runs: the MRays/s, ratios, `lookup_ns`, and how accurate the snaps were.
nlohmann::json measureThroughput(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                 VisibilityCache& cache, size_t vertices, int repetitions,
                                 uint64_t seed);

}  // namespace viscache::cli
