#pragma once
// Visibility queries answered by the cache (SPEC 7): a record near one endpoint looks up the
// distance towards the other endpoint in its map and compares it with the true distance.

#include <cstdint>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

class RecordGrid;

/// Depth comparison tolerance relative to the distance, for half-float distances and
/// surfaces seen head-on; the slope part below dominates elsewhere.
inline constexpr float kDepthBias = 0.01f;
/// Largest slope factor tan(theta) used for the slope-scaled part of the tolerance.
inline constexpr float kMaxSlope = 4.0f;

/// How visible `target` (with unit normal `targetN`, or a zero vector when unknown: then
/// the slope is taken as 1) is from
/// record `slot`, in [0, 1]: a shadow-map test with percentage-closer filtering over the
/// 2x2 texels around the direction and a slope-scaled depth bias (one texel's angular
/// footprint times tan of the angle at the target, which grows towards the map's rim where
/// texels see surfaces at grazing angles). Negative if the map does not capture the
/// direction.
float recordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target, Vec3 targetN = {});

/// Records used by one query and how they answered.
struct CachedVisibility {
    float visibility = -1.0f;  ///< w-weighted mean of the answers in [0, 1]; -1: no record captures
    int records = 0;           ///< records that answered
};

/// Visibility between `covered` (a point with normal `coveredN` near which the cache has
/// records: a VPL, or a path vertex) and `other` (normal `otherN`, zero if unknown): the
/// w-weighted average over the 3 records with the highest w to `covered`; a record whose
/// map does not capture the direction weighs 0.
/// `grid` (optional) finds the records in constant time; without it the k-d tree is asked.
CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other, Vec3 otherN = {}, const RecordGrid* grid = nullptr);

/// The records one cachedVisibility query with a grid asks, with their weights: batched
/// callers find them for many queries, prefetch (prefetchAnswers), then answer.
struct VisibilityCandidates {
    uint32_t slots[3], serials[3];
    float weights[3];
    size_t count = 0;
};
/// The candidates for a query from `covered` (normal `coveredN`), from the grid.
VisibilityCandidates visibilityCandidates(const VisibilityCache& cache, const RecordGrid& grid,
                                          Vec3 covered, Vec3 coveredN);
/// One of the candidates whose map captures the direction to `target`, picked with
/// probability proportional to w by `u` in [0, 1): its recordSees(target) is an unbiased
/// estimate of answerVisibility. kInvalidId if none captures it (or a slot was reused).
uint32_t pickAnsweringRecord(const VisibilityCache& cache, const VisibilityCandidates& candidates,
                             Vec3 target, float u);
/// Starts loading the texels recordSees(cache, slot, target) will read.
void prefetchRecordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target);
/// cachedVisibility from candidates found by visibilityCandidates.
CachedVisibility answerVisibility(const VisibilityCache& cache,
                                  const VisibilityCandidates& candidates, Vec3 other,
                                  Vec3 otherN = {});

/// Visibility between two points that both lie where the cache has records (path vertices,
/// or a VPL and a camera-visible shading point): the mean of cachedVisibility answered from
/// each end. Visibility is symmetric and the two ends' records err independently, so the
/// mean halves their disagreement (bedroom, 4000 records: 93.7% -> 95.3% agreement with exact
/// rays). Falls back to the end that answered when the other's records capture nothing.
CachedVisibility cachedVisibilityBothEnds(const VisibilityCache& cache, Vec3 a, Vec3 aN, Vec3 b,
                                          Vec3 bN);

}  // namespace viscache
