#include "viscache/analysis/ray_workload.h"

#include <tbb/parallel_for.h>

#include "viscache/util/frame.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {

RayWorkload makeDiffuseSecondaryRays(const EmbreeScene& accel, const PerspectiveCamera& camera,
                                     size_t count, uint64_t seed, int maxBounces) {
    // Fixed-size chunks, each with its own seed: the result does not depend on threads.
    constexpr size_t kChunk = 4096;
    const size_t chunks = (count + kChunk - 1) / kChunk;
    std::vector<std::vector<Ray>> rays(chunks);
    std::vector<std::vector<uint32_t>> bounces(chunks);
    tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
        const size_t want = std::min(kChunk, count - c * kChunk);
        Rng rng(hashSeed(seed, c, 0x5eed));
        size_t misses = 0;
        while (rays[c].size() < want && misses < 64 * want) {
            Ray ray = camera.generateRay(rng.nextFloat() * camera.width(),
                                         rng.nextFloat() * camera.height());
            for (int depth = 1; depth <= maxBounces && rays[c].size() < want; ++depth) {
                SurfaceHit hit;
                if (!accel.intersect(ray, &hit)) {
                    ++misses;
                    break;
                }
                Vec3 n = faceForward(hit.ng, -ray.dir);
                Vec3 dir = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next2D()));
                ray = Ray{accel.offsetOrigin(hit.p, n, dir), dir};
                rays[c].push_back(ray);
                bounces[c].push_back(uint32_t(depth));
            }
        }
    });
    RayWorkload w;
    for (size_t c = 0; c < chunks; ++c) {
        w.rays.insert(w.rays.end(), rays[c].begin(), rays[c].end());
        w.bounce.insert(w.bounce.end(), bounces[c].begin(), bounces[c].end());
    }
    return w;
}

}  // namespace viscache
