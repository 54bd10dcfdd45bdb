#include "viscache/render/cache_backend.h"

#include <chrono>
#include <memory>
#include <vector>

#include "viscache/cache/query.h"
#include "viscache/util/flag_array.h"

namespace viscache {

namespace {

/// queries[which[0]], queries[which[1]], ...: the ones an exact stream answers, together. The
/// array lives on the thread (a batch runs once per bounce of every tile) until the next call.
template <typename Query>
const std::vector<Query>& gathered(const Query* queries, const std::vector<uint32_t>& which) {
    static thread_local std::vector<Query> subset;
    subset.clear();
    for (const uint32_t i : which) subset.push_back(queries[i]);
    return subset;
}

}  // namespace

CacheBackend::CacheBackend(const EmbreeScene& accel, VisibilityCache& cache, const RecordGrid& grid,
                           const CacheBackendSettings& settings)
    : m_accel(accel),
      m_cache(cache),
      m_grid(grid),
      m_extender(accel, cache, grid),
      m_exact(accel),
      m_settings(settings),
      m_farAway(4.0f * length(accel.boundsMax() - accel.boundsMin())) {
    const Scene& scene = accel.scene();
    m_lightMesh.assign(scene.lights.size(), kInvalidId);
    for (uint32_t m = 0; m < scene.meshes.size(); ++m)
        if (scene.meshes[m].lightId < m_lightMesh.size()) m_lightMesh[scene.meshes[m].lightId] = m;
}

bool CacheBackend::cached(const ExtensionQuery& q) const {
    // The camera ray, the first bounces, specular directions and vertices in narrow gaps keep
    // the exact geometry.
    return q.bounce >= m_settings.fromBounce && !q.specular && lengthSquared(q.ng) > 0.0f &&
           !inGap(q.arrival);
}

bool CacheBackend::inGap(float arrival) const {
    return arrival < m_settings.gapScale * m_cache.scale();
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

void CacheBackend::toSurfaceHit(Vec3 from, int bounce, const CachedHit& c, bool checked,
                                float* tally, SurfaceHit* hit) const {
    if (c.record != kInvalidId) tally[c.record] += 1.0f / float(bounce);  // SPEC 5
    *hit = c.surface;
    hit->t = distance(from, c.surface.p);
    // A checked snap's vertex is where the exact ray finds it, as is an exact fallback's.
    hit->approximate = c.record != kInvalidId && !checked;
}

bool CacheBackend::nextVertex(const ExtensionQuery& q, SurfaceHit* hit) const {
    if (!cached(q)) return m_exact.nextVertex(q, hit);
    // As nextVertices: past the checked bounces kSnap snaps as the paper does.
    const bool checked = checkedBounce(q.bounce);
    const LookupMode lookup =
        m_settings.lookup == LookupMode::kSnap && !checked ? LookupMode::kSnapPaper
                                                           : m_settings.lookup;
    CachedHit c;
    if (!m_extender.extend(q.p, q.ng, q.dir, q.u, lookup, &c)) return false;
    toSurfaceHit(q.p, q.bounce, c, checked, tally(), hit);
    return true;
}

void CacheBackend::exactExtensions(const ExtensionQuery* queries, size_t count,
                                   const std::vector<uint32_t>& exact, SurfaceHit* hits,
                                   bool* found) const {
    if (exact.empty()) return;
    // A round of camera rays is all exact: it goes as it is, a coherent stream.
    if (exact.size() == count) return m_exact.nextVertices(queries, count, hits, found);
    static thread_local std::vector<SurfaceHit> exactHits;
    static thread_local FlagArray exactFound;
    const std::vector<ExtensionQuery>& exactQueries = gathered(queries, exact);
    exactHits.resize(exactQueries.size());
    bool* hit = exactFound.atLeast(exactQueries.size());
    m_exact.nextVertices(exactQueries.data(), exactQueries.size(), exactHits.data(), hit);
    for (size_t j = 0; j < exact.size(); ++j) {
        found[exact[j]] = hit[j];
        if (hit[j]) hits[exact[j]] = exactHits[j];
    }
}

void CacheBackend::snapExtensions(const ExtensionQuery* queries, const std::vector<uint32_t>& which,
                                  LookupMode mode, SurfaceHit* hits, bool* found) const {
    if (which.empty()) return;
    const bool paper = mode == LookupMode::kSnapPaper;
    static thread_local std::vector<PathExtender::Query> batch;
    static thread_local std::vector<CachedHit> cachedHits;
    static thread_local FlagArray cachedFlags;
    batch.clear();
    for (const uint32_t i : which) {
        const ExtensionQuery& q = queries[i];
        batch.push_back({q.p, q.ng, q.dir, q.u});
    }
    cachedHits.resize(batch.size());
    bool* cachedFound = cachedFlags.atLeast(batch.size());
    const auto start = std::chrono::steady_clock::now();
    m_extender.snapBatch(batch.data(), batch.size(), cachedHits.data(), cachedFound, mode);
    float* credit = tally();
    uint64_t exactAnswers = 0;
    for (size_t j = 0; j < batch.size(); ++j) {
        const uint32_t i = which[j];
        found[i] = cachedFound[j];
        exactAnswers += found[i] && cachedHits[j].record == kInvalidId;
        if (found[i])
            toSurfaceHit(queries[i].p, queries[i].bounce, cachedHits[j], !paper, credit, &hits[i]);
    }
    LookupStats& stats = m_stats.local();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats.extensions += batch.size();
    stats.extensionsExact += exactAnswers;
    stats.extensionSeconds += seconds;
    if (!paper) {
        stats.checkedExtensions += batch.size();
        stats.checkedSeconds += seconds;
    }
}

void CacheBackend::nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                                bool* found) const {
    if (m_settings.lookup != LookupMode::kSnap && m_settings.lookup != LookupMode::kSnapPaper)
        return VisibilityBackend::nextVertices(queries, count, hits, found);
    // Each query goes one way, decided once: exact ones as one stream, the cached ones into
    // snap batches, checked snaps and the paper's apart. The scratch arrays live on the
    // thread: this runs once per bounce of every tile.
    static thread_local std::vector<uint32_t> exact, checked, paper;
    exact.clear();
    checked.clear();
    paper.clear();
    for (size_t i = 0; i < count; ++i) {
        const ExtensionQuery& q = queries[i];
        (!cached(q) ? exact : checkedBounce(q.bounce) ? checked : paper).push_back(uint32_t(i));
    }
    exactExtensions(queries, count, exact, hits, found);
    snapExtensions(queries, checked, LookupMode::kSnap, hits, found);
    snapExtensions(queries, paper, LookupMode::kSnapPaper, hits, found);
}

std::optional<CachedShadows> parseCachedShadows(const std::string& name) {
    if (name == "unchecked") return CachedShadows::kUnchecked;
    if (name == "on") return CachedShadows::kAll;
    if (name == "off") return CachedShadows::kNone;
    return std::nullopt;
}

const char* cachedShadowsName(CachedShadows shadows) {
    switch (shadows) {
        case CachedShadows::kUnchecked: return "unchecked";
        case CachedShadows::kAll: return "on";
        case CachedShadows::kNone: return "off";
    }
    return "unchecked";
}

bool CacheBackend::checkedBounce(int bounce) const {
    return m_settings.lookup == LookupMode::kSnap && bounce >= m_settings.fromBounce &&
           bounce < m_settings.fromBounce + m_settings.checkedBounces;
}

bool CacheBackend::cachedShadow(const ShadowQuery& q) const {
    if (m_settings.lookup == LookupMode::kOracle || q.bounce < m_settings.fromBounce ||
        inGap(q.arrival))
        return false;
    switch (m_settings.shadows) {
        case CachedShadows::kNone: return false;
        case CachedShadows::kAll: return true;
        case CachedShadows::kUnchecked: return !checkedBounce(q.bounce);
    }
    return false;
}

CacheBackend::ShadowLookup CacheBackend::prepareShadow(const ShadowQuery& q, uint32_t slot,
                                                       uint32_t serial) const {
    ShadowLookup l;
    l.target = q.p + q.wi * std::min(q.distance, m_farAway);
    // A slot reused since the grid copied it would answer from another place.
    if (slot == kInvalidId || !RecordGrid::candidateIsCurrent(m_cache, slot, serial)) return l;
    l.record = slot;
    l.lightMesh = lightMesh(q.light);
    if (l.lightMesh != kInvalidId)
        l.footprint = meshFootprint(m_cache, slot, l.target);
    else
        l.rowCount = recordLookupRows(m_cache, slot, l.target, l.rows);
    return l;
}

void CacheBackend::prefetchShadow(const ShadowLookup& l) const {
    for (int k = 0; k < l.footprint.count; ++k) __builtin_prefetch(l.footprint.texel[k]);
    for (int k = 0; k < l.rowCount; ++k) __builtin_prefetch(l.rows[k]);
}

float CacheBackend::answerShadow(const ShadowQuery& q, const ShadowLookup& l, bool* exact) const {
    float v = -1.0f;
    if (l.record != kInvalidId) {
        v = l.lightMesh != kInvalidId ? footprintReaches(l.footprint, l.lightMesh)
                                      : recordSees(m_cache, l.record, l.target);
    }
    *exact = !(v >= 0.0f);
    return *exact ? m_exact.lightVisibility(q) : v;
}

float CacheBackend::lightVisibility(const ShadowQuery& q) const {
    if (!cachedShadow(q)) return m_exact.lightVisibility(q);
    uint32_t slot = kInvalidId, serial = 0;
    if (!m_grid.pick(q.p, q.ng, q.wi, q.u, &slot, &serial)) slot = kInvalidId;
    bool exact;
    return answerShadow(q, prepareShadow(q, slot, serial), &exact);
}

void CacheBackend::exactLightVisibilities(const ShadowQuery* queries, size_t count,
                                          const std::vector<uint32_t>& exact,
                                          float* visibility) const {
    if (exact.empty()) return;
    // Most batches are all exact (bounce 0, the checked bounce): those go as they are.
    if (exact.size() == count) return m_exact.lightVisibilities(queries, count, visibility);
    static thread_local std::vector<float> exactVisibility;
    const std::vector<ShadowQuery>& exactQueries = gathered(queries, exact);
    exactVisibility.resize(exactQueries.size());
    m_exact.lightVisibilities(exactQueries.data(), exactQueries.size(), exactVisibility.data());
    for (size_t j = 0; j < exact.size(); ++j) visibility[exact[j]] = exactVisibility[j];
}

void CacheBackend::lightVisibilities(const ShadowQuery* queries, size_t count,
                                     float* visibility) const {
    // Exact ones as one stream; the cached ones in passes over groups, as snapping does (see
    // PathExtender::snapBatch): pick the tests' records from their grid cells (in lanes,
    // pickBatch requests the cells) and request them, then locate the records' texels, then
    // request those, then answer. Prefetches run in loops of their own so that their page
    // walks overlap. The results equal lightVisibility's one by one.
    // Each query goes one way, decided once (as nextVertices does).
    static thread_local std::vector<uint32_t> exact, cachedQueries;
    exact.clear();
    cachedQueries.clear();
    for (size_t i = 0; i < count; ++i)
        (cachedShadow(queries[i]) ? cachedQueries : exact).push_back(uint32_t(i));
    exactLightVisibilities(queries, count, exact, visibility);
    if (cachedQueries.empty()) return;
    const auto start = std::chrono::steady_clock::now();
    constexpr size_t kBatch = 64;
    uint32_t slot[kBatch], serial[kBatch];
    RecordGrid::PickQuery picks[kBatch];
    ShadowLookup lookups[kBatch];
    uint64_t exactAnswers = 0;
    for (size_t begin = 0; begin < cachedQueries.size(); begin += kBatch) {
        const size_t n = std::min(kBatch, cachedQueries.size() - begin);
        const uint32_t* index = cachedQueries.data() + begin;
        for (size_t i = 0; i < n; ++i) {
            const ShadowQuery& q = queries[index[i]];
            picks[i] = {q.p, q.ng, q.wi, q.u};
        }
        m_grid.pickBatch(picks, n, slot, serial);
        for (size_t i = 0; i < n; ++i)
            if (slot[i] != kInvalidId) m_cache.prefetchRecord(slot[i]);
        for (size_t i = 0; i < n; ++i)
            lookups[i] = prepareShadow(queries[index[i]], slot[i], serial[i]);
        for (size_t i = 0; i < n; ++i)
            if (lookups[i].record != kInvalidId) prefetchShadow(lookups[i]);
        for (size_t i = 0; i < n; ++i) {
            bool exact;
            visibility[index[i]] = answerShadow(queries[index[i]], lookups[i], &exact);
            exactAnswers += exact;
        }
    }
    LookupStats& stats = m_stats.local();
    stats.lightSamples += cachedQueries.size();
    stats.lightSamplesExact += exactAnswers;
    stats.lightSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

LookupStats CacheBackend::lookupStats() const {
    LookupStats sum;
    for (const LookupStats& s : m_stats) sum += s;
    return sum;
}

LookupStats& LookupStats::operator+=(const LookupStats& o) {
    extensions += o.extensions;
    extensionsExact += o.extensionsExact;
    extensionSeconds += o.extensionSeconds;
    checkedExtensions += o.checkedExtensions;
    checkedSeconds += o.checkedSeconds;
    lightSamples += o.lightSamples;
    lightSamplesExact += o.lightSamplesExact;
    lightSeconds += o.lightSeconds;
    return *this;
}

}  // namespace viscache
