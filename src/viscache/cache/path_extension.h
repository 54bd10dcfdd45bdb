#pragma once
// Image-space path tracing's path extension (SPEC 7, paper 4.2): the next vertex of a path
// is read from a cache record's map instead of being found by tracing a ray through the BVH.

#include <cstdint>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/record_grid.h"
#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// How a cached path extension finds the next vertex.
enum class LookupMode {
    kSnap,    ///< next vertex = p_r + t_r(d) d, from the record picked near x
    kMarch,   ///< march the true ray from x through the record's distance height field
    kOracle,  ///< an exact Embree ray (separates the cache's bias from integrator bugs)
};

/// The next path vertex as the cache reports it.
struct CachedHit {
    Vec3 p;                            ///< position
    Vec3 ns;                           ///< unit shading normal (as stored: not flipped)
    Vec2 uv;
    uint32_t materialId = kInvalidId;  ///< Scene::materials index
    uint32_t meshId = kInvalidId;      ///< Scene::meshes index (emission)
    uint32_t record = kInvalidId;      ///< record that answered (kInvalidId: oracle/BVH)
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
    /// Snaps `count` queries at once. Lookups are split in two passes, choosing records and
    /// prefetching their texels first, so the random reads of many queries overlap instead
    /// of waiting for memory one at a time. found[i] is false where query i escapes.
    void snapBatch(const Query* queries, size_t count, CachedHit* hits, bool* found) const;

    /// Steps of the march along the ray (geometric in t) before the bisection.
    static constexpr int kMarchSteps = 48;

private:
    /// The record picked for a query and the texel of its map along the query's direction.
    struct Pick {
        uint32_t record = kInvalidId;  // kInvalidId: no record captures the direction
        int32_t texel = -1;
        Vec3 p;  // the record's position
    };
    /// The grid candidate a query picks (from the grid alone: no record is read).
    struct Candidate {
        uint32_t slot = kInvalidId;  // kInvalidId: no candidate with w > 0 holds dir
        uint32_t serial = 0;
    };
    Candidate choose(Vec3 x, Vec3 n, Vec3 dir, float u) const;
    /// The candidate's record and texel along dir (no record if the slot was reused).
    Pick locate(Candidate candidate, Vec3 dir) const;
    bool snapPicked(const Pick& pick, Vec3 dir, CachedHit* hit) const;
    bool march(uint32_t record, Vec3 x, Vec3 dir, CachedHit* hit) const;
    bool exact(Vec3 x, Vec3 n, Vec3 dir, CachedHit* hit) const;
    void fromTexel(uint32_t record, int32_t texel, Vec3 p, CachedHit* hit) const;

    const EmbreeScene& m_accel;
    const VisibilityCache& m_cache;
    const RecordGrid& m_grid;
    float m_marchMin, m_marchMax;
};

}  // namespace viscache
