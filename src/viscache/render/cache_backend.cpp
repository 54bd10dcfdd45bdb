#include "viscache/render/cache_backend.h"

#include <memory>
#include <vector>

#include "viscache/cache/query.h"

namespace viscache {

CacheBackend::CacheBackend(const EmbreeScene& accel, VisibilityCache& cache,
                                   const RecordGrid& grid, const CacheBackendSettings& settings)
    : m_accel(accel), m_cache(cache), m_grid(grid), m_extender(accel, cache, grid), m_exact(accel),
      m_settings(settings), m_farAway(4.0f * length(accel.boundsMax() - accel.boundsMin())) {}

bool CacheBackend::cached(int bounce, bool specular, Vec3 ng) const {
    // The camera ray, the first bounces and specular directions keep the exact geometry.
    return bounce >= m_settings.fromBounce && !specular && lengthSquared(ng) > 0.0f;
}

CacheBackend::~CacheBackend() { flushUtility(); }

float* CacheBackend::tally() const {
    std::vector<float>& t = m_tallies.local();
    if (t.size() != m_cache.capacity()) t.assign(m_cache.capacity(), 0.0f);
    return t.data();
}

void CacheBackend::flushUtility() {
    for (std::vector<float>& t : m_tallies)
        for (uint32_t slot = 0; slot < t.size(); ++slot)
            if (t[slot] != 0.0f) {
                m_cache.addUtility(slot, t[slot]);
                t[slot] = 0.0f;
            }
}

void CacheBackend::toSurfaceHit(Vec3 from, int bounce, const CachedHit& c, float* tally,
                                SurfaceHit* hit) const {
    if (c.record != kInvalidId) tally[c.record] += 1.0f / float(bounce);  // SPEC 5
    const Scene& scene = m_accel.scene();
    hit->t = distance(from, c.p);
    hit->p = c.p;
    // The texel stores the shading normal only; it stands in for the geometric one.
    hit->ns = c.ns;
    hit->ng = c.ns;
    hit->uv = c.uv;
    hit->meshId = c.meshId;
    hit->primId = kInvalidId;
    hit->materialId = c.materialId;
    hit->lightId = c.meshId != kInvalidId ? scene.meshes[c.meshId].lightId : kInvalidId;
}

bool CacheBackend::nextVertex(Vec3 p, Vec3 ng, Vec3 dir, int bounce, bool specular, float u,
                              SurfaceHit* hit) const {
    if (!cached(bounce, specular, ng))
        return m_exact.nextVertex(p, ng, dir, bounce, specular, u, hit);
    CachedHit c;
    if (!m_extender.extend(p, ng, dir, u, m_settings.lookup, &c)) return false;
    toSurfaceHit(p, bounce, c, tally(), hit);
    return true;
}

void CacheBackend::nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                                bool* found) const {
    if (m_settings.lookup != LookupMode::kSnap)
        return VisibilityBackend::nextVertices(queries, count, hits, found);
    // Exact ones at once; the cached ones gathered into one snap batch. The scratch arrays
    // live on the thread: this runs once per bounce of every tile.
    static thread_local std::vector<PathExtender::Query> batch;
    static thread_local std::vector<uint32_t> where;
    static thread_local std::vector<CachedHit> cachedHits;
    static thread_local std::unique_ptr<bool[]> cachedFound;
    static thread_local size_t foundCapacity = 0;
    batch.clear();
    where.clear();
    for (size_t i = 0; i < count; ++i) {
        const ExtensionQuery& q = queries[i];
        if (cached(q.bounce, q.specular, q.ng)) {
            batch.push_back({q.p, q.ng, q.dir, q.u});
            where.push_back(uint32_t(i));
        } else {
            found[i] = m_exact.nextVertex(q.p, q.ng, q.dir, q.bounce, q.specular, q.u, &hits[i]);
        }
    }
    if (batch.empty()) return;
    cachedHits.resize(batch.size());
    if (foundCapacity < batch.size()) {
        cachedFound.reset(new bool[batch.size()]);
        foundCapacity = batch.size();
    }
    m_extender.snapBatch(batch.data(), batch.size(), cachedHits.data(), cachedFound.get());
    float* credit = tally();
    for (size_t j = 0; j < batch.size(); ++j) {
        const uint32_t i = where[j];
        found[i] = cachedFound[j];
        if (found[i])
            toSurfaceHit(queries[i].p, queries[i].bounce, cachedHits[j], credit, &hits[i]);
    }
}

bool CacheBackend::cachedShadow(int bounce) const {
    return m_settings.shadowRays && bounce >= m_settings.fromBounce &&
           m_settings.lookup != LookupMode::kOracle;
}

uint32_t CacheBackend::shadowRecord(const ShadowQuery& q, uint32_t slot, uint32_t serial,
                                    Vec3* target) const {
    *target = q.p + q.wi * std::min(q.distance, m_farAway);
    // A slot reused since the grid copied it would answer from another place.
    return slot != kInvalidId && RecordGrid::candidateIsCurrent(m_cache, slot, serial) ? slot
                                                                                       : kInvalidId;
}

float CacheBackend::shadowAnswer(const ShadowQuery& q, uint32_t record, Vec3 target) const {
    float v = record != kInvalidId ? recordSees(m_cache, record, target) : -1.0f;
    return v >= 0.0f ? v : m_exact.lightVisibility(q.p, q.ng, q.bounce, q.wi, q.distance, q.u);
}

float CacheBackend::lightVisibility(Vec3 p, Vec3 ng, int bounce, Vec3 wi, float distance,
                                    float u) const {
    const ShadowQuery q{p, ng, wi, bounce, distance, u};
    if (!cachedShadow(bounce)) return m_exact.lightVisibility(p, ng, bounce, wi, distance, u);
    uint32_t slot = kInvalidId, serial = 0;
    if (!m_grid.pick(p, ng, wi, u, &slot, &serial)) slot = kInvalidId;
    Vec3 target;
    const uint32_t record = shadowRecord(q, slot, serial, &target);
    return shadowAnswer(q, record, target);
}

void CacheBackend::lightVisibilities(const ShadowQuery* queries, size_t count,
                                     float* visibility) const {
    // Passes over groups of tests, as snapping does (see PathExtender::snapBatch): request
    // the grid cells, then pick each test's record from its cell and request it, then locate
    // the record's texels, then request those, then answer. Prefetches run in loops of their
    // own so that their page walks overlap. The results equal lightVisibility's one by one.
    constexpr size_t kBatch = 64;
    uint32_t slot[kBatch], serial[kBatch], record[kBatch];
    Vec3 targets[kBatch];
    const TexelDistance* rows[kBatch][2];
    int rowCount[kBatch];
    for (size_t begin = 0; begin < count; begin += kBatch) {
        const size_t n = std::min(kBatch, count - begin);
        const ShadowQuery* q = queries + begin;
        for (size_t i = 0; i < n; ++i)
            if (cachedShadow(q[i].bounce)) m_grid.prefetch(q[i].p, q[i].ng);
        for (size_t i = 0; i < n; ++i) {
            slot[i] = kInvalidId;
            serial[i] = 0;
            if (cachedShadow(q[i].bounce) &&
                !m_grid.pick(q[i].p, q[i].ng, q[i].wi, q[i].u, &slot[i], &serial[i]))
                slot[i] = kInvalidId;
        }
        for (size_t i = 0; i < n; ++i)
            if (slot[i] != kInvalidId) m_cache.prefetchRecord(slot[i]);
        for (size_t i = 0; i < n; ++i) {
            record[i] = shadowRecord(q[i], slot[i], serial[i], &targets[i]);
            rowCount[i] = record[i] != kInvalidId
                              ? recordSeesRows(m_cache, record[i], targets[i], rows[i])
                              : 0;
        }
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < rowCount[i]; ++k) __builtin_prefetch(rows[i][k]);
        for (size_t i = 0; i < n; ++i)
            visibility[begin + i] = shadowAnswer(q[i], record[i], targets[i]);
    }
}

}  // namespace viscache
