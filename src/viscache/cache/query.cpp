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
    const Texel* map = cache.texels(slot);
    float visible = 0.0f, total = 0.0f;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            int ix = x0 + dx, iy = y0 + dy;
            if (ix < 0 || iy < 0 || ix >= R || iy >= R) continue;
            int32_t texel = layout.index(ix, iy);
            if (texel < 0) continue;
            float w = (dx ? tx : 1.0f - tx) * (dy ? ty : 1.0f - ty);
            total += w;
            visible += float(map[texel].distance) >= threshold ? w : 0.0f;
        }
    if (total <= 0.0f) {  // at the very rim: the nearest stored texel alone
        int32_t texel = layout.indexOf(local);
        return texel < 0 ? -1.0f : float(float(map[texel].distance) >= threshold);
    }
    return visible / total;
}

namespace {

/// w-weighted mean of the answers of `count` records (candidateIsCurrent checked when
/// `serials` is given).
CachedVisibility answer(const VisibilityCache& cache, const uint32_t* slots, const float* weights,
                        const uint32_t* serials, size_t count, Vec3 other, Vec3 otherN) {
    CachedVisibility result;
    float sum = 0.0f, total = 0.0f;
    for (size_t i = 0; i < count; ++i) {
        if (serials && !RecordGrid::candidateIsCurrent(cache, slots[i], serials[i])) continue;
        float sees = recordSees(cache, slots[i], other, otherN);
        if (sees < 0.0f) continue;
        sum += weights[i] * sees;
        total += weights[i];
        ++result.records;
    }
    if (total > 0.0f) result.visibility = sum / total;
    return result;
}

}  // namespace

CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other, Vec3 otherN, const RecordGrid* grid) {
    if (grid)
        return answerVisibility(cache, visibilityCandidates(cache, *grid, covered, coveredN), other,
                                otherN);
    uint32_t slots[3];
    float weights[3];
    size_t k = weightedNearest(cache, covered, coveredN, 3, slots, weights);
    return answer(cache, slots, weights, nullptr, k, other, otherN);
}

VisibilityCandidates visibilityCandidates(const VisibilityCache& cache, const RecordGrid& grid,
                                          Vec3 covered, Vec3 coveredN) {
    VisibilityCandidates c;
    c.count =
        grid.weightedNearest(cache, covered, coveredN, 3, c.slots, c.weights, nullptr, c.serials);
    return c;
}

uint32_t pickAnsweringRecord(const VisibilityCache& cache, const VisibilityCandidates& candidates,
                             Vec3 target, float u) {
    float weights[3], total = 0.0f;
    for (size_t i = 0; i < candidates.count; ++i) {
        const uint32_t slot = candidates.slots[i];
        bool usable =
            RecordGrid::candidateIsCurrent(cache, slot, candidates.serials[i]) &&
            dot(cache.record(slot).n, target - cache.record(slot).p) >= 0.0f;  // as recordSees
        weights[i] = usable ? candidates.weights[i] : 0.0f;
        total += weights[i];
    }
    if (!(total > 0.0f)) return kInvalidId;
    return candidates.slots[pickByWeight(weights, candidates.count, total, u)];
}

void prefetchRecordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target) {
    const MapLayout& layout = cache.layout();
    const int R = layout.resolution();
    const Record& r = cache.record(slot);
    Vec3 local = r.frame.toLocal(target - r.p);
    if (!(local.z > 0.0f)) return;
    // The two rows of recordSees' 2x2 texels (see there).
    Vec2 uv = paraboloid::fromDirection(normalize(local));
    int x = clamp(int((uv.x + 1.0f) * 0.5f * float(R)), 0, R - 1);
    int y = clamp(int((uv.y + 1.0f) * 0.5f * float(R) - 0.5f), 0, R - 2);
    const Texel* map = cache.texels(slot);
    for (int row = y; row <= y + 1; ++row)
        if (int32_t t = layout.index(x, row); t >= 0) __builtin_prefetch(&map[t]);
}

CachedVisibility answerVisibility(const VisibilityCache& cache,
                                  const VisibilityCandidates& candidates, Vec3 other, Vec3 otherN) {
    return answer(cache, candidates.slots, candidates.weights, candidates.serials, candidates.count,
                  other, otherN);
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
