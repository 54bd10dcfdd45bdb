#include "viscache/cache/importance.h"

#include <tbb/parallel_for.h>

#include "viscache/cache/neighbours.h"
#include "viscache/util/frame.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {

ImportanceSummary updateImportance(VisibilityCache& cache) {
    ImportanceSummary s;
    float maxUtility = 0.0f;
    for (uint32_t i = 0; i < cache.capacity(); ++i)
        if (cache.alive(i)) maxUtility = std::max(maxUtility, cache.utility(i));
    const float invMax = maxUtility > 0.0f ? 1.0f / maxUtility : 0.0f;
    const float alpha = cache.config().alpha;
    float lo = kInfinity, hi = -kInfinity;
    double sum = 0.0, sumSq = 0.0;
    uint32_t n = 0;
    for (uint32_t i = 0; i < cache.capacity(); ++i) {
        Record& r = cache.record(i);
        if (!r.alive) continue;
        r.gamma = importance(r.rho, cache.utility(i) * invMax, alpha);
        if (r.gamma < lo) lo = r.gamma, s.lowest = i;
        if (r.gamma > hi) hi = r.gamma, s.highest = i;
        sum += r.gamma;
        sumSq += double(r.gamma) * r.gamma;
        ++n;
    }
    if (n) {
        s.mean = sum / n;
        s.variance = std::max(0.0, sumSq / n - s.mean * s.mean);
    }
    return s;
}

void gatherCameraUtility(const EmbreeScene& accel, const PerspectiveCamera& camera,
                         VisibilityCache& cache, int paths, int fromBounce, int maxDepth,
                         uint64_t seed) {
    constexpr int kChunk = 256;
    const int chunks = (paths + kChunk - 1) / kChunk;
    tbb::parallel_for(0, chunks, [&](int c) {
        Rng rng(hashSeed(seed, uint64_t(c), 0x0771));
        for (int i = c * kChunk; i < std::min(paths, (c + 1) * kChunk); ++i) {
            Ray ray = camera.generateRay(rng.nextFloat() * camera.width(),
                                         rng.nextFloat() * camera.height());
            for (int depth = 1; depth <= maxDepth; ++depth) {
                SurfaceHit hit;
                if (!accel.intersect(ray, &hit)) break;
                Vec3 n = faceForward(hit.ng, -ray.dir);
                if (depth >= fromBounce) {
                    uint32_t slots[3];
                    float w[3];
                    size_t k = weightedNearest(cache, hit.p, n, 3, slots, w);
                    float total = 0.0f;
                    for (size_t j = 0; j < k; ++j) total += w[j];
                    float u = rng.nextFloat() * total;
                    for (size_t j = 0; j < k; ++j) {
                        if (u < w[j] || j + 1 == k) {
                            cache.addUtility(slots[j], 1.0f / float(depth));
                            break;
                        }
                        u -= w[j];
                    }
                }
                Vec3 dir = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next2D()));
                ray = Ray{accel.offsetOrigin(hit.p, n, dir), dir};
            }
        }
    });
}

}  // namespace viscache
