#include "viscache/cache/query.h"

#include <algorithm>

#include "viscache/cache/neighbours.h"
#include "viscache/cache/record_grid.h"

namespace viscache {

// Light samples pick among a vertex's records with RecordGrid::pick: as many as SPEC 7 assigns.
static_assert(RecordGrid::kPicked == kAssignedRecords);

AssignedRecords assignRecords(const VisibilityCache& cache, const RecordGrid* grid, Vec3 p,
                              Vec3 n) {
    constexpr size_t kCandidates = kGridCandidates;
    static_assert(kCandidates >= kAssignedRecords);
    uint32_t slots[kCandidates], serials[kCandidates];
    float weights[kCandidates];
    const size_t found = grid ? grid->weightedNearest(cache, p, n, kCandidates, slots, weights,
                                                      nullptr, serials)
                              : weightedNearest(cache, p, n, kCandidates, slots, weights);
    // Current candidates, highest w first, and whether p lies in front of each one's plane.
    size_t current = 0;
    bool inFront[kCandidates];
    const float behindSlope = detail::texelAngle(0.0f, cache.layout().resolution());
    for (size_t i = 0; i < found; ++i) {
        // A grid list may name a slot reused farther away since it was filled.
        if (grid && !RecordGrid::candidateIsCurrent(cache, slots[i], serials[i])) continue;
        const Record& r = cache.record(slots[i]);
        const Vec3 offset = p - r.p;
        slots[current] = slots[i];
        weights[current] = weights[i];
        inFront[current] = dot(offset, r.n) >= -behindSlope * length(offset);
        ++current;
    }
    const bool anyInFront = std::find(inFront, inFront + current, true) != inFront + current;
    AssignedRecords a;
    for (size_t i = 0; i < current && a.count < kAssignedRecords; ++i) {
        if (anyInFront && !inFront[i]) continue;
        a.slot[a.count] = slots[i];
        a.weight[a.count] = weights[i];
        ++a.count;
    }
    return a;
}

CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other, Vec3 otherN, const RecordGrid* grid) {
    AssignedRecords records = assignRecords(cache, grid, covered, coveredN);
    float normalized[kAssignedRecords];
    CachedVisibility result;
    result.visibility = assignedVisibility(cache, records, other, otherN, normalized);
    for (float w : normalized) result.records += w > 0.0f ? 1 : 0;
    return result;
}

int recordLookupRows(const VisibilityCache& cache, uint32_t slot, Vec3 target, const void** rows) {
    const MapLayout& layout = cache.layout();
    const int R = layout.resolution();
    const Record& r = cache.record(slot);
    Vec3 local = r.frame.toLocal(target - r.p);
    if (!(local.z > 0.0f)) return 0;
    // The two rows of mapSees' 2x2 texels (see there); the padded copy has both rows,
    // stored or not.
    Vec2 uv = paraboloid::fromDirection(normalize(local));
    int x = clamp(int((uv.x + 1.0f) * 0.5f * float(R)), 0, R - 1);
    int y = clamp(int((uv.y + 1.0f) * 0.5f * float(R) - 0.5f), 0, R - 2);
    const DistanceMap map = cache.distanceMap(slot);
    rows[0] = &map.base[layout.paddedIndex(x, y)];
    rows[1] = &map.base[layout.paddedIndex(x, y + 1)];
    return 2;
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
