#pragma once
// Realistic secondary-ray workloads for throughput measurements: rays leaving real path
// vertices in cosine-distributed (diffuse) directions, as a path tracer's bounces do.

#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// Secondary rays from camera-path vertices.
struct RayWorkload {
    std::vector<Ray> rays;         ///< origins offset off the surface, unit directions
    std::vector<uint32_t> bounce;  ///< path depth of each ray's origin vertex (1 = primary hit)
};

/// Traces camera paths through uniformly random pixels and, at each of their first
/// `maxBounces` vertices, records the cosine-sampled diffuse ray that continues the path,
/// until `count` rays are collected. Deterministic for a given seed.
RayWorkload makeDiffuseSecondaryRays(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                     size_t count, uint64_t seed, int maxBounces = 3);

}  // namespace viscache
