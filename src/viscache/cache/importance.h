#pragma once
// Utility and importance (SPEC 5, paper 3.2): gamma = alpha (1 - rho) + (1 - alpha) mu.

#include <cstdint>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// Summary of gamma over the live records after an update.
struct ImportanceSummary {
    uint32_t lowest = kInvalidId;   ///< slot with the lowest gamma (removed next)
    uint32_t highest = kInvalidId;  ///< slot with the highest gamma (refined next)
    double mean = 0.0;
    double variance = 0.0;  ///< the paper's Figure 5
};

/// Importance of one record from its correlation and normalised utility.
inline float importance(float rho, float mu, float alpha) {
    return alpha * (1.0f - rho) + (1.0f - alpha) * mu;
}

/// Recomputes mu = u / max u and gamma for every live record (config().alpha).
ImportanceSummary updateImportance(VisibilityCache& cache);

/// Accumulates path-tracing utility without rendering: traces `paths` camera paths with
/// diffuse bounces and, from bounce `fromBounce` on, credits the record a cached path
/// extension would pick (one of the 3 highest-w records, chosen proportionally to w) with
/// 1 / depth (SPEC 5). Deterministic for a seed.
void gatherCameraUtility(const EmbreeScene& accel, const PerspectiveCamera& camera,
                         VisibilityCache& cache, int paths, int fromBounce, int maxDepth,
                         uint64_t seed);

}  // namespace viscache
