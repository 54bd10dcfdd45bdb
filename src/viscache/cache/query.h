#pragma once
// Visibility queries answered by the cache (SPEC 7): a record near one endpoint looks up the
// distance towards the other endpoint in its map and compares it with the true distance.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "viscache/cache/visibility_cache.h"
#include "viscache/util/frame.h"

namespace viscache {

class RecordGrid;

/// Depth comparison tolerance relative to the distance, for half-float distances and
/// curved surfaces.
inline constexpr float kDepthBias = 0.01f;
/// Largest slope factor tan(theta) that a tolerance allows: how far short of a target a
/// texel's ray may meet its plane and still count (detail::ReceiverPlane::nearest).
inline constexpr float kMaxSlope = 4.0f;

namespace detail {

/// The bits of the largest half float not above t >= 0 (0 for t below the smallest normal
/// half, +inf from 2^16 on, 0 for t <= 0 and NaN). Non-negative halves order like their
/// bits, so comparing stored distances with it needs no half-to-float conversion (Imath's
/// goes through a 256 KB table, which instant radiosity's millions of lookups would keep
/// evicting). Selects, not branches: the batched lookups compute it in a vectorised loop.
inline uint32_t halfBitsAtMost(float t) {
    uint32_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    const int e = int(bits >> 23) - 127 + 15;
    uint32_t h = (uint32_t(e) << 10) | ((bits >> 13) & 0x3ffu);
    h = e >= 31 ? 0x7c00u : h;
    return t > 0.0f && e > 0 ? h : 0u;
}

/// Percentage-closer filtering over the 2x2 texels from (x0, y0) (-1 <= x0, y0 < R) with
/// bilinear weights (tx, ty): adds the weight of texels for which `sees(ix, iy, bits)` holds
/// (bits: the texel's half distance) to `visible` and of all stored texels to `total`.
template <typename Sees>
inline void filterTexels(DistanceMap map, int x0, int y0, float tx, float ty, const Sees& sees,
                         float* visible, float* total) {
    const float wx[2] = {1.0f - tx, tx}, wy[2] = {1.0f - ty, ty};
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            const uint16_t bits = map.at(x0 + dx, y0 + dy).bits();
            if (bits == kNoDistanceBits) continue;
            const float w = wx[dx] * wy[dy];
            *total += w;
            *visible += sees(x0 + dx, y0 + dy, bits) ? w : 0.0f;
        }
}

/// mapSees's answer where none of the 2x2 texels is stored (at the very rim): the nearest
/// stored texel alone.
template <typename Sees>
inline float rimAnswer(const MapLayout& layout, DistanceMap map, Vec3 local, const Sees& sees) {
    int ix, iy;
    if (!layout.nearestTexel(local, &ix, &iy)) return -1.0f;
    return float(sees(ix, iy, map.at(ix, iy).bits()));
}

/// Whether a texel sees a target on a surface (receiver-plane depth bias): its distance
/// must reach, less kDepthBias, the distance t at which the texel's ray through its centre
/// meets the target's tangent plane, where 0 < t < the target's distance; else the
/// target's distance. A texel of the surface itself so sees the target however grazing the
/// angle, and an occluder just in front of the surface hides it, where a slope-scaled bias
/// lets through what lies within tan(theta) texel widths of it (a sheet over a floor, a
/// beam under a ceiling, seen at a grazing angle). Texels whose ray meets the plane beyond
/// the target are held to the target's distance: the surface may end at the target (a
/// table's edge). And t counts no nearer than `nearest`, the slope-scaled bias at its
/// steepest: at a grazing angle a texel's ray can meet the plane far short of the target,
/// where it tells nothing of what stands between there and the target.
/// Without a division, as the lanes compare: t = num / along, stored >= t (1 - bias).
struct ReceiverPlane {
    Vec3 localNormal;  ///< the target's normal in the map's frame
    float height;      ///< (target - origin) . normal
    float dist;        ///< |target - origin|
    float nearest;     ///< dist (1 - kMaxSlope x one texel's angle towards the target)
    int resolution;    ///< R

    bool operator()(int ix, int iy, uint16_t bits) const {
        const Vec2 c = paraboloid::texelCentre(ix, iy, resolution);
        const float r2 = c.x * c.x + c.y * c.y;
        // The texel's direction is (2 u, 2 v, 1 - r2) / (1 + r2) (paraboloid::toDirection).
        const float along = 2.0f * c.x * localNormal.x + 2.0f * c.y * localNormal.y +
                            (1.0f - r2) * localNormal.z;
        const float num = height * (1.0f + r2);
        const float absAlong = std::abs(along), absNum = std::abs(num);
        const bool nearer = num * along > 0.0f && absNum < dist * absAlong;
        const float reachTimesAlong = std::max(absNum, nearest * absAlong);
        return distanceValue(TexelDistance(TexelDistance::FromBits, bits)) *
                   (nearer ? absAlong : 1.0f) >=
               (nearer ? reachTimesAlong : dist) * (1.0f - kDepthBias);
    }
};

/// One texel's angular width towards map coordinates with u^2 + v^2 = r2:
/// |d omega / du dv| = 4 / (1 + r^2)^2, so a texel of side 2/R spans 4 / (R (1 + r^2)).
inline float texelAngle(float r2, int R) { return 4.0f / (float(R) * (1.0f + r2)); }

/// ReceiverPlane::nearest for a target at `dist` whose direction has z = lz >= 0 in the
/// map's frame: there 1 + r^2 = 2 / (1 + lz), so texelAngle is 2 (1 + lz) / R, without a
/// division (the lanes compute it alike).
inline float nearestPlaneReach(float dist, float lz, int R) {
    return dist * (1.0f - kMaxSlope * (2.0f / float(R)) * (1.0f + lz));
}

/// Half bits a texel must reach to see a target of unknown orientation at `dist`, whose
/// direction has local map coordinates with u^2 + v^2 = r2: a slope-scaled bias that
/// assumes 45 degrees (the largest slope would make anything within an eighth of the
/// distance in front of the target transparent).
inline uint16_t unorientedThresholdBits(float dist, float r2, int R) {
    return uint16_t(halfBitsAtMost(dist * (1.0f - kDepthBias) - dist * texelAngle(r2, R)));
}

}  // namespace detail

/// How visible `target` (with unit normal `targetN`, or a zero vector when unknown) is from
/// a paraboloid distance map at `origin` with frame `frame` (z = the map's normal) whose
/// disc texels `map` are laid out by `layout`, in [0, 1]: a shadow-map test with
/// percentage-closer filtering over the 2x2 texels around the direction, each texel held
/// to where its ray meets the target's tangent plane (detail::ReceiverPlane), or without
/// a normal to a slope-scaled bias. Negative if the map does not capture the direction.
/// Serves cache records and instant radiosity's per-VPL shadow maps alike.
inline float mapSees(const MapLayout& layout, DistanceMap map, Vec3 origin, const Frame& frame,
                     Vec3 target, Vec3 targetN = {}) {
    Vec3 offset = target - origin;
    float dist = length(offset);
    if (!(dist > 0.0f)) return 1.0f;
    Vec3 dir = offset / dist;
    Vec3 local = frame.toLocal(dir);
    if (local.z < 0.0f) return -1.0f;

    const int R = layout.resolution();
    Vec2 uv = paraboloid::fromDirection(local);
    // Bilinear weights over the 2x2 texels whose centres surround the direction.
    float fx = (uv.x + 1.0f) * 0.5f * float(R) - 0.5f, fy = (uv.y + 1.0f) * 0.5f * float(R) - 0.5f;
    int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    float tx = fx - float(x0), ty = fy - float(y0);
    auto answer = [&](const auto& thresholdBits) {
        float visible = 0.0f, total = 0.0f;
        detail::filterTexels(map, x0, y0, tx, ty, thresholdBits, &visible, &total);
        if (total <= 0.0f) return detail::rimAnswer(layout, map, local, thresholdBits);
        return visible / total;
    };
    const float r2 = uv.x * uv.x + uv.y * uv.y;
    if (lengthSquared(targetN) > 0.0f)
        return answer(detail::ReceiverPlane{frame.toLocal(targetN), dot(offset, targetN), dist,
                                            detail::nearestPlaneReach(dist, local.z, R), R});
    // A texel sees the target when its distance is at least the threshold (rounded down to a
    // half: a tolerance of under 0.1% more).
    const uint16_t threshold = detail::unorientedThresholdBits(dist, r2, R);
    return answer([threshold](int, int, uint16_t bits) { return bits >= threshold; });
}

/// Targets for mapSeesBatch, as structure of arrays (positions and unit normals).
struct TargetBatch {
    const float *x, *y, *z, *nx, *ny, *nz;
    int count;
};

/// Most targets mapSeesBatch takes at once.
inline constexpr int kMaxBatch = 256;

/// mapSees for many targets (all with normals) against one map, in vector lanes as wide as
/// the CPU has (query_lanes.cpp): the projection, the thresholds and the 2x2 texels'
/// gathers from the padded map; out[k] as mapSees answers for target k (up to rounding).
/// Instant radiosity's shadow maps and cache records both go through it.
/// `count` <= kMaxBatch.
void mapSeesBatch(const MapLayout& layout, DistanceMap map, Vec3 origin, const Frame& frame,
                  const TargetBatch& targets, float* out);

/// Where a record's map is read for recordReachesMesh: the (up to) 2x2 texels around the
/// direction towards the target with their bilinear weights, and the distance a texel
/// must reach. Computed apart from the answer so that callers can request the texels
/// (prefetch) between the two, and project once.
struct MeshFootprint {
    const Texel* texel[4];
    float weight[4];
    int count = 0;             ///< texels in the footprint; 0: `answer` is the answer
    uint16_t nearestBits = 0;  ///< half bits of the target's distance, rounded down
    /// Without texels: -1 where the map does not capture the direction, 1 for a target at
    /// the record itself.
    float answer = -1.0f;
};

/// The footprint of `target` in record `slot`'s map (see recordReachesMesh).
inline MeshFootprint meshFootprint(const VisibilityCache& cache, uint32_t slot, Vec3 target) {
    MeshFootprint f;
    const Record& r = cache.record(slot);
    const Vec3 offset = target - r.p;
    const float dist = length(offset);
    if (!(dist > 0.0f)) {
        f.answer = 1.0f;
        return f;
    }
    const Vec3 local = r.frame.toLocal(offset / dist);
    if (local.z < 0.0f) return f;
    const MapLayout& layout = cache.layout();
    const int R = layout.resolution();
    const Vec2 uv = paraboloid::fromDirection(local);
    const float fx = (uv.x + 1.0f) * 0.5f * float(R) - 0.5f,
                fy = (uv.y + 1.0f) * 0.5f * float(R) - 0.5f;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float tx = fx - float(x0), ty = fy - float(y0);
    f.nearestBits = uint16_t(detail::halfBitsAtMost(dist));
    const Texel* texels = cache.texels(slot);
    for (int dy = 0; dy < 2; ++dy) {
        const int iy = y0 + dy;
        if (unsigned(iy) >= unsigned(R)) continue;
        const MapLayout::Row& row = layout.row(iy);
        const float wy = dy ? ty : 1.0f - ty;
        for (int dx = 0; dx < 2; ++dx) {
            const int ix = x0 + dx;
            if (ix < row.begin || ix >= row.end) continue;
            f.texel[f.count] = &texels[row.offset + uint32_t(ix - row.begin)];
            f.weight[f.count++] = (dx ? tx : 1.0f - tx) * wy;
        }
    }
    float total = 0.0f;
    for (int k = 0; k < f.count; ++k) total += f.weight[k];
    if (total <= 0.0f) {  // at the very rim: the nearest stored texel alone (as mapSees)
        const int32_t texel = layout.indexOf(local);
        f.count = 0;
        if (texel < 0) return f;
        f.texel[0] = &texels[texel];
        f.weight[0] = 1.0f;
        f.count = 1;
        return f;
    }
    for (int k = 0; k < f.count; ++k) f.weight[k] /= total;
    return f;
}

/// recordReachesMesh's answer from its footprint: reads the footprint's texels.
inline float footprintReaches(const MeshFootprint& f, uint32_t lightMesh) {
    if (f.count == 0) return f.answer;
    float visible = 0.0f;
    for (int k = 0; k < f.count; ++k) {
        const Texel& t = *f.texel[k];
        if (t.mesh == lightMesh || t.distance.bits() >= f.nearestBits) visible += f.weight[k];
    }
    return visible;
}

/// How far the light sample `target` on mesh `lightMesh` is reached from record `slot`, in
/// [0, 1] (SPEC 7's shadow test of cached vertices towards area lights): over the 2x2
/// texels around the direction, with bilinear weights, a texel reaches the light where it
/// sees the light's own mesh, or a surface not nearer than the target. No depth bias: the
/// mesh tells a window frame just in front of a light quad from the quad, which a tolerance
/// relative to the distance cannot. Negative if the map does not capture the direction.
inline float recordReachesMesh(const VisibilityCache& cache, uint32_t slot, Vec3 target,
                               uint32_t lightMesh) {
    return footprintReaches(meshFootprint(cache, slot, target), lightMesh);
}

/// Most points of a ray that a record checks besides its end (rayCheckPoints).
inline constexpr int kRayCheckPoints = 8;

/// Where a record at `origin` checks the ray from `from` along unit `dir` (of `length`)
/// before its end, as distances along the ray; returns how many (up to kRayCheckPoints).
/// A record off the ray by delta sees an occluder at distance a from `from` at an angle
/// about delta / a away from where the ray meets it, so the record's view of the ray's end
/// alone misses occluders near `from`: points at a = delta / texelAngle (beyond which the
/// parallax stays within a texel; or at half the length), half that, and so on, at most
/// kRayCheckPoints of them and none nearer than a tenth of delta, catch them. Below delta
/// the record sees the ray from the side, yet an occluder near `from` (a concave edge, a
/// fold) still stands in front of such points: with 4 points and none below delta,
/// bedroom's b1 kept 1.7x the per-pixel bias (design.md). (Checked path extensions use
/// them; for shadow rays they measured worse: points just above a surface seen at a
/// grazing angle count as blocked, and light samples came out darker.)
inline int rayCheckPoints(Vec3 origin, Vec3 from, Vec3 dir, float length, float texelAngle,
                          float* along) {
    const Vec3 offset = origin - from;
    const float delta = safeSqrt(lengthSquared(offset) - sqr(dot(offset, dir)));
    float a = std::min(0.5f * length, delta / texelAngle);
    int count = 0;
    for (; count < kRayCheckPoints && a > 0.1f * delta; a *= 0.5f) along[count++] = a;
    return count;
}

/// One point a record's map checks: the entry of its padded distance map towards the point
/// and the bits that the entry's half-float distance must reach for the record to see past.
struct PointCheck {
    uint32_t entry;
    uint16_t bits;
};

/// The check of `point` against the map of a record at `origin` with `frame` (the nearest
/// texel towards it, with kDepthBias): false where the point tells nothing (at the record
/// itself, below its horizon, or in a row that stores no texel). pointChecksBatch's lanes
/// do the same operations in the same order.
inline bool pointCheck(const MapLayout& layout, Vec3 origin, const Frame& frame, Vec3 point,
                       PointCheck* out) {
    const Vec3 offset = point - origin;
    const float dist = length(offset);
    if (!(dist > 0.0f)) return false;
    const Vec3 local = frame.toLocal(offset / dist);
    int ix, iy;
    if (local.z < 0.0f || !layout.nearestTexel(local, &ix, &iy)) return false;
    *out = {layout.paddedIndex(ix, iy),
            uint16_t(detail::halfBitsAtMost(dist * (1.0f - kDepthBias)))};
    return true;
}

/// The checks of the points `from + dir * along[k]` against record `slot`'s map (pointCheck);
/// points that tell nothing are left out. Returns how many; reads the record, not its map
/// (callers prefetch).
inline int pointChecks(const VisibilityCache& cache, uint32_t slot, Vec3 from, Vec3 dir,
                       const float* along, int count, PointCheck* out) {
    const Record& r = cache.record(slot);
    int n = 0;
    for (int k = 0; k < count; ++k)
        n += pointCheck(cache.layout(), r.p, r.frame, from + dir * along[k], &out[n]);
    return n;
}

/// Points for pointChecksBatch, as structure of arrays: each point, and the position and
/// frame of the record that checks it (copied: the records differ from point to point).
struct PointCheckBatch {
    static constexpr int kMax = 512;
    alignas(64) float x[kMax], y[kMax], z[kMax];     ///< the points
    alignas(64) float px[kMax], py[kMax], pz[kMax];  ///< the checking records' positions
    alignas(64) float tx[kMax], ty[kMax], tz[kMax];  ///< their frames: t,
    alignas(64) float bx[kMax], by[kMax], bz[kMax];  ///< b
    alignas(64) float nx[kMax], ny[kMax], nz[kMax];  ///< and n
    int count = 0;

    /// Point `q` (from + dir * along, as pointChecks forms it), checked by record `r`.
    void add(const Record& r, Vec3 q) {
        const int k = count++;
        x[k] = q.x, y[k] = q.y, z[k] = q.z;
        px[k] = r.p.x, py[k] = r.p.y, pz[k] = r.p.z;
        tx[k] = r.frame.t.x, ty[k] = r.frame.t.y, tz[k] = r.frame.t.z;
        bx[k] = r.frame.b.x, by[k] = r.frame.b.y, bz[k] = r.frame.b.z;
        nx[k] = r.frame.n.x, ny[k] = r.frame.n.y, nz[k] = r.frame.n.z;
    }
};

/// pointChecks for many points at once, each against its own record, in vector lanes as
/// wide as the CPU has (point_check_lanes.cpp). Point k's check is {entry[k], bits[k]}
/// where valid[k] is nonzero; zero where pointChecks would leave the point out (at the
/// record itself, below its horizon, or in an empty row). The same entries and bits as
/// pointChecks, bit for bit. The arrays hold at least points.count entries.
void pointChecksBatch(const MapLayout& layout, const PointCheckBatch& points, uint32_t* entry,
                      uint16_t* bits, uint8_t* valid);

/// True if record `slot` sees past every checked point (no surface in front of one).
inline bool pointsFree(const VisibilityCache& cache, uint32_t slot, const PointCheck* checks,
                       int count) {
    const DistanceMap map = cache.distanceMap(slot);
    for (int k = 0; k < count; ++k)
        if (map.base[checks[k].entry].bits() < checks[k].bits) return false;
    return true;
}

/// mapSees for the map of record `slot`.
inline float recordSees(const VisibilityCache& cache, uint32_t slot, Vec3 target,
                        Vec3 targetN = {}) {
    const Record& r = cache.record(slot);
    return mapSees(cache.layout(), cache.distanceMap(slot), r.p, r.frame, target, targetN);
}

/// Records a VPL (or any point) takes its visibility from (SPEC 7, paper 4.1).
inline constexpr int kAssignedRecords = 3;

/// The kAssignedRecords records with the highest w to a point, assigned once per VPL, less
/// those whose plane it lies behind (assignRecords).
struct AssignedRecords {
    uint32_t slot[kAssignedRecords];
    float weight[kAssignedRecords];  ///< w (queryWeight), not normalised, highest first
    int count = 0;
};

/// The records with the highest w for (p, n): from `grid` in constant time where given,
/// otherwise from the cache's k-d tree. Among the kGridCandidates highest, a record whose
/// tangent plane p lies behind by more than one texel's angle (4 / R) times its distance is
/// left out, unless that would leave none: from there its map sees the far side of the
/// surface that hides p (a VPL in the gap under a sheet took the sheet's records, which
/// see the room).
AssignedRecords assignRecords(const VisibilityCache& cache, const RecordGrid* grid, Vec3 p, Vec3 n);

/// Visibility of `target` (normal `targetN`, zero if unknown) from the point the records were
/// assigned to: the average of the records' answers weighted by w, where a record whose map
/// does not capture the direction weighs 0. `normalized` (may be null, else
/// kAssignedRecords entries) receives the weights actually used, normalised to sum to 1 (all
/// 0 when no record captures): what the records earn as utility. -1 if no record captures.
/// (Inline: instant radiosity calls it for every pixel and VPL.)
inline float assignedVisibility(const VisibilityCache& cache, const AssignedRecords& records,
                                Vec3 target, Vec3 targetN = {}, float* normalized = nullptr) {
    float sees[kAssignedRecords], w[kAssignedRecords];
    float total = 0.0f;
    for (int i = 0; i < records.count; ++i) {
        sees[i] = recordSees(cache, records.slot[i], target, targetN);
        w[i] = sees[i] < 0.0f ? 0.0f : records.weight[i];  // not captured: weight 0
        total += w[i];
    }
    float visibility = 0.0f;
    const float inv = total > 0.0f ? 1.0f / total : 0.0f;
    for (int i = 0; i < kAssignedRecords; ++i) {
        float wi = i < records.count ? w[i] * inv : 0.0f;
        if (normalized) normalized[i] = wi;
        if (wi > 0.0f) visibility += wi * sees[i];
    }
    return total > 0.0f ? visibility : -1.0f;
}

/// Records used by one query and how they answered.
struct CachedVisibility {
    float visibility = -1.0f;  ///< w-weighted mean of the answers in [0, 1]; -1: no record captures
    int records = 0;           ///< records that answered
};

/// Visibility between `covered` (a point with normal `coveredN` near which the cache has
/// records: a VPL, or a path vertex) and `other` (normal `otherN`, zero if unknown): the
/// w-weighted average over the records that assignRecords gives `covered` (the 3 with the
/// highest w, less those whose plane it lies behind); a record whose map does not capture
/// the direction weighs 0.
/// `grid` (optional) finds the records in constant time; without it the k-d tree is asked.
CachedVisibility cachedVisibility(const VisibilityCache& cache, Vec3 covered, Vec3 coveredN,
                                  Vec3 other, Vec3 otherN = {}, const RecordGrid* grid = nullptr);

/// Where the 2 rows start that recordSees(cache, slot, target) will read of the record's
/// distance copy, for the caller to prefetch; returns how many (0 below the horizon).
/// Reads the record.
int recordLookupRows(const VisibilityCache& cache, uint32_t slot, Vec3 target, const void** rows);

/// Visibility between two points that both lie where the cache has records (path vertices,
/// or a VPL and a camera-visible shading point): the mean of cachedVisibility answered from
/// each end. Visibility is symmetric and the two ends' records err independently, so the
/// mean halves their disagreement (bedroom, 4000 records: 93.7% -> 95.3% agreement with exact
/// rays). Falls back to the end that answered when the other's records capture nothing.
CachedVisibility cachedVisibilityBothEnds(const VisibilityCache& cache, Vec3 a, Vec3 aN, Vec3 b,
                                          Vec3 bN);

/// combineAssignedAnswers works in lanes of up to this many targets (AVX-512's floats).
inline constexpr int kCombineLanes = 16;

/// The second half of assignedVisibilityBatch, for callers that have the records' answers
/// already: sees[i][k] is record i's mapSees answer for target k (-1: not captured), for
/// i < records.count. visibility[k] is the w-weighted mean of the answers of the records
/// that capture target k (a record that does not weighs 0), -1 where none does.
/// `utility[i]` grows by the sum of record i's normalised weights over the targets, and the
/// count of targets no record captures is returned; targets with lit[k] <= 0 count for
/// neither (`lit` may be null: all count). In Highway vectors (query_lanes.cpp): sees and
/// lit must be readable and visibility writable up to `count` rounded up to a multiple of
/// kCombineLanes (entries past `count` are ignored).
int combineAssignedAnswers(const AssignedRecords& records,
                           const float* const sees[kAssignedRecords], const float* lit, int count,
                           float* visibility, float* utility);

/// assignedVisibility for many targets: visibility[k] for target k (-1 where no record
/// captures it); `utility[i]` (kAssignedRecords entries) is increased by the sum over targets
/// of record i's normalised weight. Returns how many targets no record captured.
/// `visibility` must have room for targets.count rounded up to kCombineLanes.
inline int assignedVisibilityBatch(const VisibilityCache& cache, const AssignedRecords& records,
                                   const TargetBatch& targets, float* visibility, float* utility) {
    alignas(64) float sees[kAssignedRecords][kMaxBatch];
    const float* rows[kAssignedRecords] = {sees[0], sees[1], sees[2]};
    for (int i = 0; i < records.count; ++i) {
        const Record& r = cache.record(records.slot[i]);
        mapSeesBatch(cache.layout(), cache.distanceMap(records.slot[i]), r.p, r.frame, targets,
                     sees[i]);
        // The lanes past the last target read defined values.
        std::fill(sees[i] + targets.count,
                  sees[i] + std::min(kMaxBatch, (targets.count + kCombineLanes - 1) /
                                                    kCombineLanes * kCombineLanes),
                  0.0f);
    }
    return combineAssignedAnswers(records, rows, nullptr, targets.count, visibility, utility);
}

}  // namespace viscache
