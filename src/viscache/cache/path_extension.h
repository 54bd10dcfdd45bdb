#pragma once
// Image-space path tracing's path extension (SPEC 7, paper 4.2): the next vertex of a path
// is read from a cache record's map instead of being found by tracing a ray through the BVH.

#include <cstdint>
#include <optional>
#include <string>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/query.h"
#include "viscache/cache/record_grid.h"
#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// How a cached path extension finds the next vertex.
enum class LookupMode {
    /// Where x's ray meets the plane of the surface the record saw along d, confirmed by
    /// the record's map (PathExtender::snapBatch); an exact ray where it is not.
    kSnap,
    kSnapPaper,  ///< the paper's snap: next vertex = p_r + t_r(d) d, never checked
    kMarch,      ///< march the true ray from x through the record's distance height field
    kOracle,     ///< an exact Embree ray (separates the cache's bias from integrator bugs)
};

/// "snap", "snap-paper", "march" or "oracle"; nullopt for any other name.
std::optional<LookupMode> parseLookupMode(const std::string& name);
/// The name parseLookupMode takes for `mode`.
const char* lookupModeName(LookupMode mode);

/// The next path vertex as the cache reports it: the surface, and the record that found it.
/// A vertex read from a texel knows its mesh but not its triangle (primId kInvalidId), and
/// its stored shading normal (not flipped) stands in for the geometric one; a vertex that
/// an exact ray found (record kInvalidId) has all of SurfaceHit's fields.
struct CachedHit {
    SurfaceHit surface;            ///< t is left to the caller, who knows where the path was
    uint32_t record = kInvalidId;  ///< record that answered (kInvalidId: oracle/BVH)
};

/// Answers path extensions from a cache and its candidate grid.
class PathExtender {
public:
    /// All three must outlive the extender.
    PathExtender(const EmbreeScene& accel, const VisibilityCache& cache, const RecordGrid& grid);

    /// Extends the path at x (unit normal n facing the side the path leaves on) in unit
    /// direction `dir`; `u` in [0,1) picks the record proportionally to w among the 3 with the
    /// highest w. Returns false when the path escapes. Falls back to the BVH when no record
    /// near x captures `dir`.
    bool extend(Vec3 x, Vec3 n, Vec3 dir, float u, LookupMode mode, CachedHit* hit) const;

    /// One path extension of a batch.
    struct Query {
        Vec3 x, n, dir;
        float u;
    };
    /// Snaps `count` queries at once (kSnap, or kSnapPaper with `paper`). Lookups go in
    /// passes over groups, each prefetching what the next reads (grid cells, records,
    /// texels, the check's texels), so the random reads of many queries overlap instead of
    /// waiting for memory one at a time. found[i] is false where query i escapes.
    ///
    /// kSnap's vertex lies where the query's own ray meets the plane of the surface that the
    /// picked texel saw (its point and stored normal), not at the record's distance along d
    /// from the record (kSnapPaper): on planar surfaces that removes the parallax between x
    /// and the record and the quantisation of d to the texel's direction, which put the
    /// paper's vertex off the surface (often behind it, where every shadow ray from it is
    /// blocked). The record's map then checks the vertex: the record's texel towards it
    /// must see a surface whose plane holds it, and nothing in front of the points of the ray
    /// from x where occluders near x would hide the vertex from x but not from the record
    /// (rayCheckPoints). Where it does not
    /// (the plane ends at an edge, or x and the record see different surfaces), or the ray
    /// meets the plane nowhere near the texel's point, an exact ray answers. The vertex is
    /// lifted off the plane by the half-float distance's rounding, on x's side.
    /// `mode` is kSnap or kSnapPaper (the paper's snaps, unchecked).
    void snapBatch(const Query* queries, size_t count, CachedHit* hits, bool* found,
                   LookupMode mode = LookupMode::kSnap) const;

    /// Queries snapBatch looks up together, each pass over them prefetching for the next.
    static constexpr size_t kSnapGroup = 64;
    /// Steps of the march along the ray (geometric in t) before the bisection.
    static constexpr int kMarchSteps = 48;
    /// Snapping meets the texel's plane only where the ray is steeper than this to it.
    static constexpr float kMinPlaneCosine = 0.05f;
    /// ... and only this many times its parallax and footprint away from the texel's point.
    static constexpr float kPlaneReach = 4.0f;
    /// How far along the ray the checking texel's plane may lie from the vertex, relative to
    /// the vertex's distance from the record: the half-float distances' rounding, and the
    /// curvature of a surface over about a texel.
    static constexpr float kCheckTolerance = 0.01f;
    /// Largest relative rounding of a half-float distance (half of its 2^-10 ulp).
    static constexpr float kHalfRounding = 1.0f / 2048.0f;

private:
    /// The record picked for a query and the texel of its map along the query's direction.
    struct Pick {
        uint32_t record = kInvalidId;  // kInvalidId: no record captures the direction
        int32_t texel = -1;
        Vec3 p;         // the record's position
        Vec3 texelDir;  // world direction of the texel's centre: the ray its map rendered
    };
    /// The grid candidate a query picks (from the grid alone: no record is read).
    struct Candidate {
        uint32_t slot = kInvalidId;  // kInvalidId: no candidate with w > 0 holds dir
        uint32_t serial = 0;
    };
    /// The candidate for a query in `mode`, by RecordGrid::pick with behindSlope(mode).
    Candidate choose(Vec3 x, Vec3 n, Vec3 dir, float u, LookupMode mode) const;
    /// choose for up to kSnapGroup queries at once (RecordGrid::pickBatch) in `mode`.
    void chooseBatch(const Query* queries, size_t count, LookupMode mode, Candidate* out) const;
    /// RecordGrid::pick's behindSlope for `mode`: a texel's angle for checked snaps (kSnap),
    /// kEitherSide for the others. A checked snap trusts the record's view of the space
    /// near x; from a point under a sheet or a fold, a record on top of it sees the room,
    /// and the ray points (rayCheckPoints) lie below its horizon, where they tell nothing.
    /// Up to a texel's angle behind the plane is within what the map resolves (the
    /// neighbours on a gently curved surface, the grid's rounding of the normals). The
    /// paper's snaps keep every candidate: their vertices lie off their surfaces, often
    /// behind them, and the next query from such a vertex would find no record (tried: a
    /// quarter of b1's extensions and light samples went to exact rays, from points behind
    /// their surfaces, and bedroom came out 5% dark).
    float behindSlope(LookupMode mode) const {
        return mode == LookupMode::kSnap ? m_texelAngle : RecordGrid::kEitherSide;
    }
    /// The texel of record r's map holding world direction dir (-1: none), and the world
    /// direction of its centre.
    int32_t texelTowards(const Record& r, Vec3 dir, Vec3* centre) const;
    /// The candidate's record and texel along dir (no record if the slot was reused).
    Pick locate(Candidate candidate, Vec3 dir) const;
    /// A snap before its check: the vertex on the query's ray and the texel that checks it.
    struct Snap {
        enum State : uint8_t { kEscaped, kExact, kCheck } state = kExact;
        int32_t check = -1;  // texel of the picked record's map towards p
        Vec3 checkDir;       // its centre's direction
        Vec3 p;              // where the query's ray meets the picked texel's plane (kCheck)
        float along = 0;     // p's distance along the ray
        float distance = 0;  // from the record to p
        int rayPoints = 0;   // points of the ray from x the map checks too (rayCheckPoints)
        float pointAlong[kRayCheckPoints];  // their distances along the ray
        int points = 0;      // their checks (pointChecks; points below the horizon tell nothing)
        PointCheck pointChecks[kRayCheckPoints];
    };
    /// The paper's snap (kSnapPaper): false where the texel saw nothing.
    bool snapPaper(const Pick& pick, Vec3 dir, CachedHit* hit) const;
    /// kSnap's first half: reads the picked texel (its payload goes into `hit`), meets its
    /// plane with the ray from x along dir and finds the texel that checks the vertex, the
    /// one towards it from the record, and the points of the ray the map checks as well
    /// (their checks are left to checkRayPoints, or to snapBatch's lanes).
    Snap planeSnap(const Pick& pick, Vec3 x, Vec3 dir, CachedHit* hit) const;
    /// The checks of the snap's ray points, one by one.
    void checkRayPoints(const Pick& pick, Vec3 x, Vec3 dir, Snap* snap) const;
    /// checkRayPoints for a group's snaps (at most kSnapGroup), the points' projections in
    /// lanes.
    void checkRayPointsBatch(const Pick* picks, const Query* queries, size_t count,
                             Snap* snaps) const;
    /// kSnap's second half: true if the check's texel confirms the vertex (then `hit` gets
    /// its position, on the check's plane, and the check's payload); false where an exact
    /// ray must answer.
    bool confirm(const Pick& pick, const Snap& snap, Vec3 x, Vec3 dir, CachedHit* hit) const;
    /// The surface point that the picked record's texel with centre direction texelDir saw
    /// at stored distance t.
    Vec3 texelPoint(const Pick& pick, Vec3 texelDir, float t) const;
    /// What the cache alone makes of a plane snap (kSnap): an escape the map confirms, a
    /// confirmed vertex, or neither, which leaves the query to an exact ray.
    enum class Resolution { kEscaped, kHit, kNeedsExact };
    Resolution resolveCached(const Pick& pick, const Snap& snap, Vec3 x, Vec3 dir,
                             CachedHit* hit) const;
    /// kSnap's answer from a plane snap: resolveCached, else the exact ray.
    bool resolve(const Pick& pick, const Snap& snap, Vec3 x, Vec3 n, Vec3 dir,
                 CachedHit* hit) const;
    /// The exact rays of the queries `which` (indices into queries, hits and found) of a
    /// snap batch, traced as one stream.
    void exactBatch(const Query* queries, const uint32_t* which, size_t count, CachedHit* hits,
                    bool* found) const;
    /// kSnap for one query.
    bool snap(const Pick& pick, Vec3 x, Vec3 n, Vec3 dir, CachedHit* hit) const;
    bool march(uint32_t record, Vec3 x, Vec3 dir, CachedHit* hit) const;
    bool exact(Vec3 x, Vec3 n, Vec3 dir, CachedHit* hit) const;
    void fromTexel(uint32_t record, int32_t texel, Vec3 p, CachedHit* hit) const;

    const EmbreeScene& m_accel;
    const VisibilityCache& m_cache;
    const RecordGrid& m_grid;
    float m_marchMin, m_marchMax;
    float m_texelAngle;  // radians one texel spans at the map's centre
    float m_mapOffset;   // MapRenderer's ray origin offset
    float m_epsilon;     // the scene's ray epsilon
};

}  // namespace viscache
