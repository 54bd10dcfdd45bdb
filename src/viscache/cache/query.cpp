#include "viscache/cache/query.h"

#include "viscache/cache/neighbours.h"

namespace viscache {

int recordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target) {
    const Record& r = cache.record(slot);
    Vec3 offset = target - r.p;
    float dist = length(offset);
    if (!(dist > 0.0f)) return 1;
    Vec3 dir = offset / dist;
    Vec3 local = r.frame.toLocal(dir);
    if (local.z < 0.0f) return -1;
    int32_t texel = cache.layout().indexOf(local);
    if (texel < 0) return -1;
    float t = float(cache.distances(slot)[texel]);
    Vec2 uv = paraboloid::fromDirection(local);
    float bias = kDepthBias + kRimDepthBias * (uv.x * uv.x + uv.y * uv.y);
    return t >= dist * (1.0f - bias) ? 1 : 0;
}

CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other) {
    uint32_t slots[3];
    float weights[3];
    size_t k = weightedNearest(cache, covered, coveredN, 3, slots, weights);
    CachedVisibility result;
    float sum = 0.0f, total = 0.0f;
    for (size_t i = 0; i < k; ++i) {
        int sees = recordSees(cache, slots[i], other);
        if (sees < 0) continue;
        sum += weights[i] * float(sees);
        total += weights[i];
        ++result.records;
    }
    if (total > 0.0f) result.visibility = sum / total;
    return result;
}

}  // namespace viscache
