#pragma once
// Realistic workloads for measurements: the vertices of camera paths with diffuse bounces,
// and the secondary rays that continue them, as a path tracer's bounces do.

#include <cstdint>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/camera.h"

namespace viscache {

/// A vertex of a camera path and the diffuse direction the path continues in.
struct PathVertex {
    Vec3 p;         ///< position on the surface
    Vec3 n;         ///< geometric normal, facing the incoming ray
    Vec3 next;      ///< cosine-sampled outgoing direction around n
    uint32_t depth; ///< 1 = primary hit
};

/// Traces camera paths through uniformly random pixels with cosine-sampled bounces and
/// returns their first `maxBounces` vertices, `count` in all. Deterministic for a seed.
std::vector<PathVertex> makeCameraPathVertices(const EmbreeScene& accel,
                                               const PerspectiveCamera& camera, size_t count,
                                               uint64_t seed, int maxBounces = 3);

/// Secondary rays from camera-path vertices.
struct RayWorkload {
    std::vector<Ray> rays;         ///< origins offset off the surface, unit directions
    std::vector<uint32_t> bounce;  ///< path depth of each ray's origin vertex (1 = primary hit)
};

/// The rays continuing `count` camera-path vertices (makeCameraPathVertices).
RayWorkload makeDiffuseSecondaryRays(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                     size_t count, uint64_t seed, int maxBounces = 3);

}  // namespace viscache
