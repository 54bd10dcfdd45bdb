#include "viscache/cache/refinement.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

#include "viscache/cache/neighbours.h"

namespace viscache {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/// Interleaves the bits of a 10-bit integer with two zeros between each.
uint32_t spreadBits(uint32_t v) {
    v = (v | (v << 16)) & 0x030000ff;
    v = (v | (v << 8)) & 0x0300f00f;
    v = (v | (v << 4)) & 0x030c30c3;
    v = (v | (v << 2)) & 0x09249249;
    return v;
}

/// `slots` in Morton order of their records' positions: consecutive maps are then rendered
/// from nearby points and touch the same BVH nodes, which stay in the caches.
std::vector<uint32_t> spatiallySorted(const VisibilityCache& cache, std::vector<uint32_t> slots) {
    Vec3 lo(kInfinity, kInfinity, kInfinity), hi = -lo;
    for (uint32_t s : slots) {
        lo = min(lo, cache.record(s).p);
        hi = max(hi, cache.record(s).p);
    }
    Vec3 extent = max(hi - lo, Vec3(1e-6f, 1e-6f, 1e-6f));
    std::vector<std::pair<uint32_t, uint32_t>> keyed;
    keyed.reserve(slots.size());
    for (uint32_t s : slots) {
        Vec3 q = (cache.record(s).p - lo) * Vec3(1023.0f / extent.x, 1023.0f / extent.y,
                                                  1023.0f / extent.z);
        uint32_t code = spreadBits(uint32_t(q.x)) | (spreadBits(uint32_t(q.y)) << 1) |
                        (spreadBits(uint32_t(q.z)) << 2);
        keyed.emplace_back(code, s);
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < keyed.size(); ++i) slots[i] = keyed[i].second;
    return slots;
}

}  // namespace

CacheRefiner::CacheRefiner(const EmbreeScene& accel, VisibilityCache& cache, uint64_t seed,
                           const PlacementSettings& placement)
    : m_accel(accel), m_cache(cache), m_renderer(accel, cache),
      m_correlation(cache.layout(), cache.config().correlationDirections), m_placement(placement),
      m_rng(hashSeed(seed, 0x4ef1)) {}

BuildTimings CacheRefiner::build(const PerspectiveCamera& camera, uint32_t count) {
    BuildTimings t;
    auto t0 = Clock::now();
    InitialDistributionSettings settings;
    settings.count = count;
    settings.seed = hashSeed(m_rng.nextUint());
    distributeInitialRecords(m_accel, camera, m_cache, settings);
    t.distribute = msSince(t0) * 1e-3;
    t0 = Clock::now();
    const std::vector<uint32_t> slots = spatiallySorted(m_cache, m_cache.liveSlots());
    m_renderer.renderAll(slots);
    t.renderMaps = msSince(t0) * 1e-3;
    t0 = Clock::now();
    m_cache.updateScale();
    tbb::parallel_for(size_t(0), slots.size(), [&](size_t i) { linkNeighbours(m_cache, slots[i]); });
    t.link = msSince(t0) * 1e-3;
    t0 = Clock::now();
    tbb::parallel_for(size_t(0), slots.size(), [&](size_t i) {
        m_cache.record(slots[i]).rho = m_correlation.correlation(m_cache, slots[i]);
    });
    t.correlation = msSince(t0) * 1e-3;
    return t;
}

void CacheRefiner::relinkAll() {
    m_cache.updateScale();
    const std::vector<uint32_t> slots = spatiallySorted(m_cache, m_cache.liveSlots());
    tbb::parallel_for(size_t(0), slots.size(), [&](size_t i) { linkNeighbours(m_cache, slots[i]); });
    tbb::parallel_for(size_t(0), slots.size(), [&](size_t i) {
        m_cache.record(slots[i]).rho = m_correlation.correlation(m_cache, slots[i]);
    });
}

StepResult CacheRefiner::step() {
    StepResult result;
    StepTimings& t = result.timings;
    if (m_cache.size() == 0) return result;

    auto t0 = Clock::now();
    result.importance = updateImportance(m_cache);
    const uint32_t j = result.importance.highest;
    const bool full = m_cache.full();
    const uint32_t i = full ? result.importance.lowest : kInvalidId;
    t.findRecords = msSince(t0);

    t0 = Clock::now();
    std::optional<RecordCandidate> candidate = placeNear(m_accel, m_cache, j, m_rng, m_placement);
    t.placeRecord = msSince(t0);
    if (!candidate) return result;  // nothing reachable near j: leave the cache as it is

    // Records that linked to i must find new neighbours, as must i's own neighbours.
    t0 = Clock::now();
    std::vector<uint32_t> update;
    if (i != kInvalidId) {
        for (uint32_t s = 0; s < m_cache.capacity(); ++s) {
            const Record& r = m_cache.record(s);
            if (!r.alive || s == i) continue;
            if (std::find(r.neighbours.begin(), r.neighbours.end(), i) != r.neighbours.end())
                update.push_back(s);
        }
        for (uint32_t n : m_cache.record(i).neighbours)
            if (n != kInvalidId && n != i && m_cache.alive(n)) update.push_back(n);
    }
    t.markNeighbours = msSince(t0);

    t0 = Clock::now();
    if (i != kInvalidId) {
        result.removedAt = m_cache.record(i).p;
        m_cache.removeRecord(i);
        result.removed = i;
    }
    const uint32_t k = m_cache.addRecord(candidate->p, candidate->n);
    result.added = k;
    result.placed = true;
    t.updateIndex = msSince(t0);

    t0 = Clock::now();
    m_renderer.render(k);
    t.renderMap = msSince(t0);

    t0 = Clock::now();
    if (++m_stepsSinceScale >= kScaleInterval) {
        m_cache.updateScale();
        m_stepsSinceScale = 0;
    }
    linkNeighbours(m_cache, k);
    update.push_back(k);
    for (uint32_t n : m_cache.record(k).neighbours)
        if (n != kInvalidId) update.push_back(n);
    std::sort(update.begin(), update.end());
    update.erase(std::unique(update.begin(), update.end()), update.end());
    for (uint32_t s : update)
        if (s != k) linkNeighbours(m_cache, s);
    t.findNeighbours = msSince(t0);

    t0 = Clock::now();
    tbb::parallel_for(size_t(0), update.size(), [&](size_t u) {
        m_cache.record(update[u]).rho = m_correlation.correlation(m_cache, update[u]);
    });
    t.correlation = msSince(t0);
    result.updated = uint32_t(update.size());
    return result;
}

}  // namespace viscache
