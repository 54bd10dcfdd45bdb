#include "viscache/analysis/ray_workload.h"

#include <tbb/parallel_for.h>

#include "viscache/util/frame.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {

std::vector<PathVertex> makeCameraPathVertices(const EmbreeScene& accel,
                                               const PerspectiveCamera& camera, size_t count,
                                               uint64_t seed, int maxBounces) {
    // Fixed-size chunks, each with its own seed: the result does not depend on threads.
    constexpr size_t kChunk = 4096;
    const size_t chunks = (count + kChunk - 1) / kChunk;
    std::vector<std::vector<PathVertex>> parts(chunks);
    tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
        const size_t want = std::min(kChunk, count - c * kChunk);
        std::vector<PathVertex>& out = parts[c];
        out.reserve(want);
        Rng rng(hashSeed(seed, c, 0x5eed));
        size_t misses = 0;
        while (out.size() < want && misses < 64 * want) {
            Ray ray = camera.generateRay(rng.nextFloat() * camera.width(),
                                         rng.nextFloat() * camera.height());
            for (int depth = 1; depth <= maxBounces && out.size() < want; ++depth) {
                SurfaceHit hit;
                if (!accel.intersect(ray, &hit)) {
                    ++misses;
                    break;
                }
                Vec3 n = faceForward(hit.ng, -ray.dir);
                Vec3 dir = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next2D()));
                out.push_back(PathVertex{hit.p, n, dir, uint32_t(depth)});
                ray = Ray{accel.offsetOrigin(hit.p, n, dir), dir};
            }
        }
    });
    std::vector<PathVertex> all;
    all.reserve(count);
    for (auto& part : parts) all.insert(all.end(), part.begin(), part.end());
    return all;
}

RayWorkload makeDiffuseSecondaryRays(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                     size_t count, uint64_t seed, int maxBounces) {
    RayWorkload w;
    for (const PathVertex& v : makeCameraPathVertices(accel, camera, count, seed, maxBounces)) {
        w.rays.push_back(Ray{accel.offsetOrigin(v.p, v.n, v.next), v.next});
        w.bounce.push_back(v.depth);
    }
    return w;
}

}  // namespace viscache
