#pragma once
// The cached visibility backend of `cache-path` (SPEC 7, paper 4.2): from bounce b on, path
// extensions and shadow tests are answered by the visibility cache instead of the BVH.

#include <tbb/enumerable_thread_specific.h>

#include <optional>
#include <string>
#include <vector>

#include "viscache/cache/path_extension.h"
#include "viscache/cache/query.h"
#include "viscache/cache/record_grid.h"
#include "viscache/render/visibility.h"

namespace viscache {

/// Which cached vertices test their light samples through the cache (SPEC 7); the others
/// trace exact shadow rays.
enum class CachedShadows : uint8_t {
    kNone,       ///< none: every light sample is an exact shadow ray
    /// The bounces past the checked ones (kSnap's first checkedBounces cached bounces; with
    /// other lookups every cached bounce asks the cache). A checked snap's vertex lies on the
    /// surface an exact ray finds, where an exact shadow ray is right and the record's answer
    /// is not always (parallax against window frames near the vertex): a random choice among
    /// three records that adds noise, and light where the vertex is shadowed. The paper's
    /// vertices lie off their surface, often behind it, where exact rays would be blocked.
    /// The choice goes by bounce: at the deeper bounces a vertex that an exact ray found
    /// (after a specular bounce, or where no record could answer) asks the cache too, as
    /// with kAll.
    kUnchecked,
    kAll,  ///< every cached vertex (the paper)
};

/// "unchecked", "on" (every cached vertex) or "off"; nullopt for any other name.
std::optional<CachedShadows> parseCachedShadows(const std::string& name);
/// The name parseCachedShadows takes for `shadows`.
const char* cachedShadowsName(CachedShadows shadows);

/// Settings of the cached backend.
struct CacheBackendSettings {
    int fromBounce = 2;                   ///< extensions with this many bounces or more use the cache
    LookupMode lookup = LookupMode::kSnap;  ///< kOracle: every cache lookup is an exact ray
    /// kSnap: the first this many cached bounces are checked snaps, deeper ones snap as the
    /// paper does (kSnapPaper). The first cached vertex carries the most light, and a
    /// checked snap costs 2.5-3 times the paper's: on bedroom and classroom (2026-12-18),
    /// checking the first only met the bias targets of issue 14 at 1.0-1.1x `path`'s speed,
    /// where checking all ran at 0.7-0.9x.
    int checkedBounces = 1;
    CachedShadows shadows = CachedShadows::kUnchecked;  ///< light samples through the cache
    /// A vertex that a segment shorter than gapScale x the cache's scale s reached (SPEC 4:
    /// the records' typical spacing) lies in a gap narrower than the records resolve, such
    /// as between a mattress and the sheet over it: its extension and light samples are
    /// exact rays. 0: every vertex of a cached bounce asks the cache. At 1 the window
    /// reveals and the bed's edges kept a bright bias; 2 removed most of it (design.md).
    float gapScale = 2.0f;

    /// The first bounce whose extensions the cache answers without a check (the paper's
    /// snap): from there on a bounce costs a fraction of an exact ray.
    int firstUncheckedBounce() const {
        return fromBounce + (lookup == LookupMode::kSnap ? checkedBounces : 0);
    }
};

/// What a render's cached lookups cost, measured inside it (`render --stats`: lookup_ns):
/// the thread time spent in the batched cached path extensions and light samples, exact
/// rays that answer for the cache included.
struct LookupStats {
    uint64_t extensions = 0;         ///< path extensions asked of the cache
    uint64_t extensionsExact = 0;    ///< of those, answered by an exact ray after all
    double extensionSeconds = 0;     ///< thread time answering them
    uint64_t checkedExtensions = 0;  ///< of the extensions, those answered by checked snaps
    double checkedSeconds = 0;       ///< of the thread time, theirs
    uint64_t lightSamples = 0;       ///< light samples tested through the cache
    uint64_t lightSamplesExact = 0;  ///< of those, answered by an exact ray after all
    double lightSeconds = 0;         ///< thread time answering them
    LookupStats& operator+=(const LookupStats& other);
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

    bool nextVertex(const ExtensionQuery& q, SurfaceHit* hit) const override;
    /// From cached vertices: one of the 3 records with the highest w, picked with
    /// probability proportional to w among those whose map captures the light's direction,
    /// answers (an unbiased estimate of their w-weighted mean, at a third of the lookups).
    /// Towards an area light it answers by the texels' meshes (recordReachesMesh, SPEC 7),
    /// towards other lights by depth (recordSees).
    float lightVisibility(const ShadowQuery& q) const override;
    /// Snap extensions of the batch go through PathExtender::snapBatch together.
    void nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                      bool* found) const override;
    void lightVisibilities(const ShadowQuery* queries, size_t count,
                           float* visibility) const override;
    /// The batched lookups' counts and times so far, summed over threads.
    LookupStats lookupStats() const;

private:
    bool cached(const ExtensionQuery& q) const;      // extension through the cache?
    bool cachedShadow(const ShadowQuery& q) const;   // light sample through the cache?
    bool inGap(float arrival) const;                 // see CacheBackendSettings::gapScale
    /// A cached bounce whose extensions are checked snaps (kSnap's first checkedBounces).
    bool checkedBounce(int bounce) const;
    /// The batch's light samples `exact` (indices, ascending), by exact shadow rays as one
    /// stream.
    void exactLightVisibilities(const ShadowQuery* queries, size_t count,
                                const std::vector<uint32_t>& exact, float* visibility) const;
    /// The batch's extensions `exact` (indices, ascending), by exact rays as one stream.
    void exactExtensions(const ExtensionQuery* queries, size_t count,
                         const std::vector<uint32_t>& exact, SurfaceHit* hits,
                         bool* found) const;
    /// The batch's extensions `which` as one snap batch (`mode`: kSnap, checked, or the
    /// paper's kSnapPaper), with their utility credits and lookup statistics.
    void snapExtensions(const ExtensionQuery* queries, const std::vector<uint32_t>& which,
                        LookupMode mode, SurfaceHit* hits, bool* found) const;
    /// A cached light sample's lookup before its answer: the record it asks (the grid's
    /// pick, kInvalidId for none or a slot reused since the grid copied it), the point it
    /// tests (distant lights stand far away), and what of the record's map it will read.
    struct ShadowLookup {
        uint32_t record = kInvalidId;
        uint32_t lightMesh = kInvalidId;  // the light's mesh (the texels' mesh test)
        Vec3 target;
        MeshFootprint footprint;          // towards an area light: the texels it reads
        const void* rows[2];              // towards other lights: the distance rows
        int rowCount = 0;
    };
    /// The lookup of `q` from the grid's pick (`slot`, `serial`; kInvalidId for none);
    /// reads the record.
    ShadowLookup prepareShadow(const ShadowQuery& q, uint32_t slot, uint32_t serial) const;
    /// Requests the map entries the answer reads.
    void prefetchShadow(const ShadowLookup& lookup) const;
    /// The record's answer, or an exact ray's (`exact`) where it has none: a reused slot, or
    /// a map that misses the direction after all (near a record's horizon and while
    /// refinement moves records some answers are exact instead of cached, never wrong).
    float answerShadow(const ShadowQuery& q, const ShadowLookup& lookup, bool* exact) const;
    /// Scene::meshes index of light `light`'s emitting mesh; kInvalidId for lights without
    /// one (point, spot, distant, infinite).
    uint32_t lightMesh(uint32_t light) const {
        return light < m_lightMesh.size() ? m_lightMesh[light] : kInvalidId;
    }
    /// This thread's utility tally, one entry per cache slot.
    float* tally() const;
    /// The integrator's view of a cached vertex reached from `from` (by a checked snap or
    /// not); credits the record in `tally`.
    void toSurfaceHit(Vec3 from, int bounce, const CachedHit& c, bool checked, float* tally,
                      SurfaceHit* hit) const;

    const EmbreeScene& m_accel;
    VisibilityCache& m_cache;
    const RecordGrid& m_grid;
    PathExtender m_extender;
    ExactVisibility m_exact;
    CacheBackendSettings m_settings;
    float m_farAway;  // stands in for the position of distant and infinite lights
    std::vector<uint32_t> m_lightMesh;  // per Scene::lights entry (lightMesh)
    mutable tbb::enumerable_thread_specific<std::vector<float>> m_tallies;
    mutable tbb::enumerable_thread_specific<LookupStats> m_stats;
};

}  // namespace viscache
