#include "viscache/cache/query.h"

#include <cmath>

#include "viscache/cache/neighbours.h"
#include "viscache/cache/record_grid.h"

namespace viscache {

float recordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target, Vec3 targetN) {
    const Record& r = cache.record(slot);
    Vec3 offset = target - r.p;
    float dist = length(offset);
    if (!(dist > 0.0f)) return 1.0f;
    Vec3 dir = offset / dist;
    Vec3 local = r.frame.toLocal(dir);
    if (local.z < 0.0f) return -1.0f;

    const MapLayout& layout = cache.layout();
    const int R = layout.resolution();
    Vec2 uv = paraboloid::fromDirection(local);
    float r2 = uv.x * uv.x + uv.y * uv.y;
    // Angular width of one texel here: |d omega / du dv| = 4 / (1 + r^2)^2, so one texel of
    // side 2/R spans 4 / (R (1 + r^2)) radians.
    float texelAngle = 4.0f / (float(R) * (1.0f + r2));
    // Without the target's normal (a light sample, say) assume 45 degrees: the largest slope
    // would make anything within an eighth of the distance in front of the target transparent.
    float slope = 1.0f;
    if (lengthSquared(targetN) > 0.0f) {
        float c = std::abs(dot(targetN, dir));
        slope = c > 0.0f ? std::min(kMaxSlope, safeSqrt(1.0f - c * c) / c) : kMaxSlope;
    }
    float threshold = dist * (1.0f - kDepthBias) - dist * texelAngle * slope;

    // Bilinear weights over the 2x2 texels whose centres surround the direction.
    float fx = (uv.x + 1.0f) * 0.5f * float(R) - 0.5f, fy = (uv.y + 1.0f) * 0.5f * float(R) - 0.5f;
    int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    float tx = fx - float(x0), ty = fy - float(y0);
    const TexelDistance* map = cache.distances(slot);
    float visible = 0.0f, total = 0.0f;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            int ix = x0 + dx, iy = y0 + dy;
            if (ix < 0 || iy < 0 || ix >= R || iy >= R) continue;
            int32_t texel = layout.index(ix, iy);
            if (texel < 0) continue;
            float w = (dx ? tx : 1.0f - tx) * (dy ? ty : 1.0f - ty);
            total += w;
            visible += float(map[texel]) >= threshold ? w : 0.0f;
        }
    if (total <= 0.0f) {  // at the very rim: the nearest stored texel alone
        int32_t texel = layout.indexOf(local);
        return texel < 0 ? -1.0f : float(float(map[texel]) >= threshold);
    }
    return visible / total;
}

CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other, Vec3 otherN, const RecordGrid* grid) {
    uint32_t slots[3], serials[3];
    float weights[3];
    size_t k = grid ? grid->weightedNearest(cache, covered, coveredN, 3, slots, weights, nullptr,
                                            nullptr, serials)
                    : weightedNearest(cache, covered, coveredN, 3, slots, weights);
    CachedVisibility result;
    float sum = 0.0f, total = 0.0f;
    for (size_t i = 0; i < k; ++i) {
        if (grid && !RecordGrid::candidateIsCurrent(cache, slots[i], serials[i])) continue;
        float sees = recordSees(cache, slots[i], other, otherN);
        if (sees < 0.0f) continue;
        sum += weights[i] * sees;
        total += weights[i];
        ++result.records;
    }
    if (total > 0.0f) result.visibility = sum / total;
    return result;
}

CachedVisibility cachedVisibilityBothEnds(const VisibilityCache& cache, Vec3 a, Vec3 aN, Vec3 b,
                                          Vec3 bN) {
    CachedVisibility fromB = cachedVisibility(cache, b, bN, a, aN);
    CachedVisibility fromA = cachedVisibility(cache, a, aN, b, bN);
    if (fromA.visibility < 0.0f) return fromB;
    if (fromB.visibility < 0.0f) return fromA;
    return {0.5f * (fromA.visibility + fromB.visibility), fromA.records + fromB.records};
}

}  // namespace viscache
