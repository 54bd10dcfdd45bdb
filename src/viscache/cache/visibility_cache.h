#pragma once
// The visibility cache (SPEC 2): records with paraboloid distance maps and their payload,
// a spatial index over them, and the statistics refinement needs. Storage for `capacity`
// records is allocated once, so memory never grows past the budget it was sized from.

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "viscache/cache/map_layout.h"
#include "viscache/cache/record.h"
#include "viscache/cache/record_index.h"
#include "viscache/cache/texel.h"
#include "viscache/util/large_array.h"

namespace viscache {

/// Parameters of a cache; the defaults are the paper's.
struct CacheConfig {
    int mapResolution = 128;     ///< R: maps are R x R texels (disc texels stored)
    uint32_t capacity = 4000;    ///< maximum number of records
    float alpha = 0.5f;          ///< importance: weight of (1 - rho) against utility (SPEC 5)
    int correlationDirections = 1024;  ///< D of SPEC 5
    int neighbourCandidates = 16;      ///< spatially nearest records considered for links
};

/// Records and maps of the visibility cache.
class VisibilityCache {
public:
    explicit VisibilityCache(const CacheConfig& config);

    /// Bytes one record costs at map resolution R (maps, payload, record and statistics).
    static size_t bytesPerRecord(int resolution);
    /// The largest capacity whose storage fits in `bytes` (0 if not even one record fits).
    static uint32_t capacityForBudget(size_t bytes, int resolution);
    /// Bytes allocated for the whole capacity (what bytesPerRecord * capacity promises).
    size_t bytes() const;

    const CacheConfig& config() const { return m_config; }
    /// Changes the importance weight alpha (SPEC 5) for the next refinement steps; Error
    /// outside [0, 1].
    void setAlpha(float alpha);
    const MapLayout& layout() const { return m_layout; }
    uint32_t capacity() const { return m_config.capacity; }
    /// Number of live records.
    uint32_t size() const { return m_size; }
    bool full() const { return m_size == m_config.capacity; }

    /// Places a record at p with normal n in a free slot (its map is left to be rendered).
    /// Throws Error when the cache is full.
    uint32_t addRecord(Vec3 p, Vec3 n);
    /// Frees a slot (links of other records to it stay until they are updated).
    void removeRecord(uint32_t slot);
    bool alive(uint32_t slot) const { return m_records[slot].alive; }
    const Record& record(uint32_t slot) const { return m_records[slot]; }
    Record& record(uint32_t slot) { return m_records[slot]; }
    /// Starts loading record `slot` into the cache (batched queries read many at random).
    void prefetchRecord(uint32_t slot) const {
        const char* r = reinterpret_cast<const char*>(&m_records[slot]);
        __builtin_prefetch(r);
        __builtin_prefetch(r + sizeof(Record) - 1);
    }
    /// Slots of all live records, ascending.
    std::vector<uint32_t> liveSlots() const;

    /// The maps' storage is not initialised: a slot's map is valid once it was rendered.
    Texel* texels(uint32_t slot) { return &m_texelData[size_t(slot) * m_texels]; }
    const Texel* texels(uint32_t slot) const { return &m_texelData[size_t(slot) * m_texels]; }
    /// The distances of record `slot`'s map, as visibility queries read them: a copy of the
    /// texels' distances, 2 bytes per texel in a padded square (texel.h), so that the many
    /// lookups into one map (instant radiosity's pixels) stay in the core's cache and vector
    /// lanes gather their 2x2 texels without bounds. Whoever writes a slot's texels keeps it
    /// in step: MapRenderer writes both, others call syncDistances.
    DistanceMap distanceMap(uint32_t slot) const {
        return {&m_distanceData[size_t(slot) * m_padded], uint32_t(m_layout.paddedSide())};
    }
    /// The padded distance copy of record `slot`, for writers of its texels (entries outside
    /// the disc hold kNoDistanceBits from the start and must keep it).
    TexelDistance* distances(uint32_t slot) { return &m_distanceData[size_t(slot) * m_padded]; }
    /// Copies the distances of record `slot`'s texels into distanceMap(slot) (after writing
    /// texels other than through MapRenderer: loading a file, tests).
    void syncDistances(uint32_t slot);

    /// Packed texel of record `slot` that holds world direction `dir`, or -1 if the record's
    /// hemisphere does not capture it.
    int32_t texelOf(uint32_t slot, Vec3 dir) const {
        Vec3 local = m_records[slot].frame.toLocal(dir);
        if (local.z < 0.0f) return -1;
        return m_layout.indexOf(local);
    }
    /// Distance stored along world direction `dir` from record `slot`: kInfinity where the
    /// map saw nothing, negative if the direction is not captured.
    float distanceAlong(uint32_t slot, Vec3 dir) const {
        Vec3 local = m_records[slot].frame.toLocal(dir);
        int ix, iy;
        if (local.z < 0.0f || !m_layout.nearestTexel(local, &ix, &iy)) return -1.0f;
        return distanceValue(distanceMap(slot).at(ix, iy));
    }

    /// Up to k nearest live records to p (closest first).
    size_t nearest(Vec3 p, size_t k, uint32_t* slots, float* distancesSquared = nullptr) const {
        return m_index.nearest(p, k, slots, distancesSquared);
    }
    /// Scene scale s of SPEC 4: the median distance from a record to its K-th nearest record.
    float scale() const { return m_scale; }
    /// Recomputes scale() from the live records.
    void updateScale();
    void setScale(float s) { m_scale = s; }

    /// Utility of SPEC 5, accumulated concurrently by renderers.
    void addUtility(uint32_t slot, float amount) {
        m_utility[slot].fetch_add(amount, std::memory_order_relaxed);
    }
    float utility(uint32_t slot) const { return m_utility[slot].load(std::memory_order_relaxed); }
    /// Multiplies every record's utility by `factor` (0 resets): called once per frame so a
    /// moving camera re-weights the cache.
    void decayUtility(float factor);

private:
    CacheConfig m_config;
    MapLayout m_layout;
    uint32_t m_texels;
    uint32_t m_padded;  // entries of a padded distance map
    std::vector<Record> m_records;
    LargeArray<Texel> m_texelData;  // capacity x texels, left uninitialised
    LargeArray<TexelDistance> m_distanceData;  // capacity x padded maps: the distances again
    std::unique_ptr<std::atomic<float>[]> m_utility;
    std::vector<uint32_t> m_freeSlots;
    RecordIndex m_index;
    uint32_t m_size = 0;
    uint32_t m_serial = 0;
    float m_scale = 1.0f;
};

}  // namespace viscache
