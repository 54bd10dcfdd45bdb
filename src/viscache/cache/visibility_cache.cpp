#include "viscache/cache/visibility_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "viscache/util/error.h"
#include "viscache/util/memory.h"

namespace viscache {

namespace {

/// `config`, once its capacity is known to fit in memory: checked before the first member
/// (the record index) allocates anything from it.
void checkAlpha(float alpha) {
    if (!(alpha >= 0.0f && alpha <= 1.0f))
        throw Error("the visibility cache's alpha must be between 0 and 1, got " +
                    std::to_string(alpha));
}

const CacheConfig& checkedConfig(const CacheConfig& config) {
    if (config.capacity == 0) throw Error("the visibility cache needs a capacity of at least 1");
    checkAlpha(config.alpha);
    const double perRecord = double(VisibilityCache::bytesPerRecord(config.mapResolution));
    requireMemory(perRecord * config.capacity,
                  "a visibility cache of " + std::to_string(config.capacity) +
                      " records at map resolution " + std::to_string(config.mapResolution));
    return config;
}

}  // namespace

void VisibilityCache::setAlpha(float alpha) {
    checkAlpha(alpha);
    m_config.alpha = alpha;
}

VisibilityCache::VisibilityCache(const CacheConfig& config)
    : m_config(checkedConfig(config)),
      m_layout(config.mapResolution),
      m_texels(m_layout.texelCount()),
      m_padded(m_layout.paddedCount()),
      m_index(size_t(config.capacity) * 64 + 1024) {
    m_records.resize(config.capacity);
    // Uninitialised: pages are touched for the first time when maps are rendered.
    m_texelData = LargeArray<Texel>(size_t(config.capacity) * m_texels);
    m_texelData.touch([](size_t n, auto&& f) { tbb::parallel_for(size_t(0), n, f); });
    // Every entry written: the ones outside the disc keep kNoDistanceBits for good.
    m_distanceData = LargeArray<TexelDistance>(size_t(config.capacity) * m_padded);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(config.capacity) * m_padded, 1 << 16),
                      [&](const tbb::blocked_range<size_t>& r) {
                          std::fill(&m_distanceData[r.begin()], &m_distanceData[0] + r.end(),
                                    TexelDistance(TexelDistance::FromBits, kNoDistanceBits));
                      });
    m_utility.reset(new std::atomic<float>[config.capacity]);
    for (uint32_t i = 0; i < config.capacity; ++i) m_utility[i] = 0.0f;
    m_freeSlots.reserve(config.capacity);
    for (uint32_t i = config.capacity; i-- > 0;) m_freeSlots.push_back(i);
}

size_t VisibilityCache::bytesPerRecord(int resolution) {
    MapLayout layout(resolution);
    return size_t(layout.texelCount()) * sizeof(Texel) +
           size_t(layout.paddedCount()) * sizeof(TexelDistance) + sizeof(Record) +
           sizeof(std::atomic<float>);
}

void VisibilityCache::syncDistances(uint32_t slot) {
    const Texel* from = texels(slot);
    TexelDistance* to = distances(slot);
    for (uint32_t t = 0; t < m_texels; ++t) to[m_layout.paddedOf(t)] = from[t].distance;
}

uint32_t VisibilityCache::capacityForBudget(size_t bytes, int resolution) {
    return uint32_t(std::min<size_t>(bytes / bytesPerRecord(resolution), 0xfffffffeu));
}

size_t VisibilityCache::bytes() const { return bytesPerRecord(m_config.mapResolution) * capacity(); }

uint32_t VisibilityCache::addRecord(Vec3 p, Vec3 n) {
    if (m_freeSlots.empty())
        throw Error("the visibility cache is full (" + std::to_string(capacity()) + " records)");
    uint32_t slot = m_freeSlots.back();
    m_freeSlots.pop_back();
    Record& r = m_records[slot];
    r = Record{};
    r.p = p;
    r.n = normalize(n);
    r.frame = Frame::fromNormal(r.n);
    r.alive = true;
    r.serial = m_serial++;
    r.indexPoint = m_index.insert(slot, p);
    m_utility[slot] = 0.0f;
    ++m_size;
    return slot;
}

void VisibilityCache::removeRecord(uint32_t slot) {
    Record& r = m_records[slot];
    if (!r.alive) return;
    m_index.remove(r.indexPoint);
    r.alive = false;
    m_utility[slot] = 0.0f;
    m_freeSlots.push_back(slot);
    --m_size;
}

std::vector<uint32_t> VisibilityCache::liveSlots() const {
    std::vector<uint32_t> slots;
    slots.reserve(m_size);
    for (uint32_t i = 0; i < capacity(); ++i)
        if (m_records[i].alive) slots.push_back(i);
    return slots;
}

void VisibilityCache::updateScale() {
    std::vector<float> kth;
    kth.reserve(m_size);
    uint32_t slots[kNeighbourCount + 1];
    float d2[kNeighbourCount + 1];
    for (uint32_t i = 0; i < capacity(); ++i) {
        if (!m_records[i].alive) continue;
        // The record itself is its own nearest point: ask for K + 1.
        size_t n = nearest(m_records[i].p, kNeighbourCount + 1, slots, d2);
        if (n == kNeighbourCount + 1) kth.push_back(std::sqrt(d2[kNeighbourCount]));
    }
    if (kth.empty()) return;
    std::nth_element(kth.begin(), kth.begin() + kth.size() / 2, kth.end());
    m_scale = std::max(kth[kth.size() / 2], 1e-6f);
}

void VisibilityCache::decayUtility(float factor) {
    for (uint32_t i = 0; i < capacity(); ++i)
        m_utility[i].store(m_utility[i].load(std::memory_order_relaxed) * factor,
                           std::memory_order_relaxed);
}

}  // namespace viscache
