#include "viscache/cache/neighbours.h"

#include <algorithm>
#include <cmath>

namespace viscache {

float neighbourWeight(Vec3 p, Vec3 n, Vec3 pOther, Vec3 nOther, float scale) {
    Vec3 offset = pOther - p;
    float d = length(offset);
    if (!(d > 0.0f)) return 0.0f;
    const float c = std::max(0.0f, dot(n, nOther));
    if (c == 0.0f) return 0.0f;
    float orientation = 1.0f;
    for (int i = 0; i < kOrientationExponent; ++i) orientation *= c;
    float spatial = 1.0f / (1.0f + d / scale);
    float surfaceOffset = 1.0f - std::min(1.0f, std::abs(dot(n, offset / d)));
    return orientation * spatial * surfaceOffset;
}

float queryWeight(Vec3 p, Vec3 n, Vec3 recordP, Vec3 recordN, float scale) {
    if (lengthSquared(recordP - p) > sqr(1e-6f * scale))
        return neighbourWeight(p, n, recordP, recordN, scale);
    const float c = std::max(0.0f, dot(n, recordN));
    float orientation = 1.0f;
    for (int i = 0; i < kOrientationExponent; ++i) orientation *= c;
    return orientation;
}

namespace {

/// Keeps the `k` highest (weight, slot) pairs, highest first.
size_t topByWeight(size_t count, const uint32_t* candidates, const float* weights, size_t k,
                   uint32_t* slots, float* outWeights) {
    size_t n = 0;
    for (size_t c = 0; c < count; ++c) {
        float w = weights[c];
        if (!(w > 0.0f)) continue;
        size_t pos = n < k ? n++ : k;
        if (pos == k && w <= outWeights[k - 1]) continue;
        if (pos == k) pos = k - 1;
        while (pos > 0 && outWeights[pos - 1] < w) {
            outWeights[pos] = outWeights[pos - 1];
            slots[pos] = slots[pos - 1];
            --pos;
        }
        outWeights[pos] = w;
        slots[pos] = candidates[c];
    }
    return n;
}

}  // namespace

size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k, uint32_t* slots,
                       float* weights, uint32_t exclude) {
    uint32_t candidates[RecordIndex::kMaxQuery];
    float w[RecordIndex::kMaxQuery];
    size_t found = cache.nearest(p, size_t(cache.config().neighbourCandidates), candidates);
    for (size_t c = 0; c < found; ++c) {
        const Record& r = cache.record(candidates[c]);
        w[c] = candidates[c] == exclude ? 0.0f : queryWeight(p, n, r.p, r.n, cache.scale());
    }
    return topByWeight(found, candidates, w, k, slots, weights);
}

void linkNeighbours(VisibilityCache& cache, uint32_t slot) {
    Record& r = cache.record(slot);
    uint32_t slots[kNeighbourCount];
    float weights[kNeighbourCount];
    size_t n = weightedNearest(cache, r.p, r.n, kNeighbourCount, slots, weights, slot);
    for (int i = 0; i < kNeighbourCount; ++i) r.neighbours[i] = size_t(i) < n ? slots[i] : kInvalidId;
}

}  // namespace viscache
