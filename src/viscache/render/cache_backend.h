#pragma once
// The cached visibility backend of `cache-path` (SPEC 7, paper 4.2): from bounce b on, path
// extensions and shadow tests are answered by the visibility cache instead of the BVH.

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "viscache/cache/path_extension.h"
#include "viscache/cache/record_grid.h"
#include "viscache/render/visibility.h"

namespace viscache {

/// Settings of the cached backend.
struct CacheBackendSettings {
    int fromBounce = 2;                   ///< extensions with this many bounces or more use the cache
    LookupMode lookup = LookupMode::kSnap;  ///< kOracle: every cache lookup is an exact ray
    bool shadowRays = true;               ///< light samples of cached vertices use the cache too
};

/// Path extension and light visibility through the cache, with utility accounting.
class CacheBackend : public VisibilityBackend {
public:
    /// All references must outlive the backend; the grid must be current (rebuild it after
    /// the cache changes).
    CacheBackend(const EmbreeScene& accel, VisibilityCache& cache, const RecordGrid& grid,
                     const CacheBackendSettings& settings);
    /// Hands the utility still tallied to the cache (flushUtility).
    ~CacheBackend() override;

    /// Adds the utility that lookups credited since the last call to the cache's records.
    /// Lookups tally it per thread, without atomics (an atomic add on a record shared with
    /// other threads cost about a twentieth of the render); call this on one thread after
    /// rendering and before the cache changes or its utility is read.
    void flushUtility();

    bool nextVertex(Vec3 p, Vec3 ng, Vec3 dir, int bounce, bool specular, float u,
                    SurfaceHit* hit) const override;
    /// From cached vertices: one of the 3 records with the highest w, picked with
    /// probability proportional to w among those whose map captures the light's direction,
    /// answers (an unbiased estimate of their w-weighted mean, at a third of the lookups).
    float lightVisibility(Vec3 p, Vec3 ng, int bounce, Vec3 wi, float distance,
                          float u) const override;
    /// Snap extensions of the batch go through PathExtender::snapBatch together.
    void nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                      bool* found) const override;
    void lightVisibilities(const ShadowQuery* queries, size_t count,
                           float* visibility) const override;

private:
    bool cached(int bounce, bool specular, Vec3 ng) const;  // extension through the cache?
    bool cachedShadow(int bounce) const;                    // light sample through the cache?
    /// The record a cached light sample asks: the grid's pick (`slot`, `serial`; kInvalidId
    /// for none), one of the 3 highest-w candidates at the vertex whose hemisphere holds the
    /// light's direction (by the grid's quantised normals), picked by w; kInvalidId if that
    /// slot was reused since. Also the point it tests (`target`: distant lights stand far
    /// away). A reused slot, or a map that misses the direction after all, is answered by an
    /// exact ray (shadowAnswer): near a record's horizon and while refinement moves records
    /// some answers are exact instead of cached, never wrong.
    uint32_t shadowRecord(const ShadowQuery& q, uint32_t slot, uint32_t serial, Vec3* target) const;
    /// The record's answer, or an exact ray where it has none.
    float shadowAnswer(const ShadowQuery& q, uint32_t record, Vec3 target) const;
    /// This thread's utility tally, one entry per cache slot.
    float* tally() const;
    /// The integrator's view of a cached vertex reached from `from`; credits the record in
    /// `tally`.
    void toSurfaceHit(Vec3 from, int bounce, const CachedHit& c, float* tally,
                      SurfaceHit* hit) const;

    const EmbreeScene& m_accel;
    VisibilityCache& m_cache;
    const RecordGrid& m_grid;
    PathExtender m_extender;
    ExactVisibility m_exact;
    CacheBackendSettings m_settings;
    float m_farAway;  // stands in for the position of distant and infinite lights
    mutable tbb::enumerable_thread_specific<std::vector<float>> m_tallies;
};

}  // namespace viscache
