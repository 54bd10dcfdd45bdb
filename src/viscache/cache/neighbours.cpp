#include "viscache/cache/neighbours.h"

#include <algorithm>
#include <cmath>

namespace viscache {

size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k, uint32_t* slots,
                       float* weights, uint32_t exclude) {
    uint32_t candidates[RecordIndex::kMaxQuery];
    float w[RecordIndex::kMaxQuery];
    size_t found = cache.nearest(p, size_t(cache.config().neighbourCandidates), candidates);
    for (size_t c = 0; c < found; ++c) {
        const Record& r = cache.record(candidates[c]);
        w[c] = candidates[c] == exclude ? 0.0f : queryWeight(p, n, r.p, r.n, 1.0f / cache.scale());
    }
    size_t count = 0;
    for (size_t c = 0; c < found; ++c)
        count = insertByWeight(w[c], candidates[c], count, k, weights, slots);
    return count;
}

void linkNeighbours(VisibilityCache& cache, uint32_t slot) {
    Record& r = cache.record(slot);
    uint32_t slots[kNeighbourCount];
    float weights[kNeighbourCount];
    size_t n = weightedNearest(cache, r.p, r.n, kNeighbourCount, slots, weights, slot);
    for (int i = 0; i < kNeighbourCount; ++i) r.neighbours[i] = size_t(i) < n ? slots[i] : kInvalidId;
}

}  // namespace viscache
