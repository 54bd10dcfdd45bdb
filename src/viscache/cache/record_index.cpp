#include "viscache/cache/record_index.h"

// nanoflann 1.4's dynamic index leaves a bounding box uninitialised until its first build,
// which GCC 12 reports at every instantiation; the library is correct, so silence it here.
#pragma GCC diagnostic push
#if !defined(__clang__)  // clang (the fuzz build) has no such warning and would warn about it
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>

namespace viscache {

struct RecordIndex::Tree {
    using Index = nanoflann::KDTreeSingleIndexDynamicAdaptor<
        nanoflann::L2_Simple_Adaptor<float, RecordIndex::Cloud>, RecordIndex::Cloud, 3, uint32_t>;
    Index index;
    Tree(const RecordIndex::Cloud& cloud, size_t expected)
        : index(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), expected) {}
};

RecordIndex::RecordIndex(size_t expectedPoints)
    : m_tree(std::make_unique<Tree>(m_cloud, std::max<size_t>(expectedPoints, 16))) {}

RecordIndex::~RecordIndex() = default;

uint32_t RecordIndex::insert(uint32_t slot, Vec3 p) {
    uint32_t id = uint32_t(m_cloud.points.size());
    m_cloud.points.push_back(p);
    m_slotOfPoint.push_back(slot);
    m_tree->index.addPoints(id, id);
    ++m_live;
    return id;
}

void RecordIndex::remove(uint32_t pointId) {
    m_tree->index.removePoint(pointId);
    --m_live;
}

size_t RecordIndex::nearest(Vec3 p, size_t k, uint32_t* slots, float* distancesSquared) const {
    if (k == 0 || m_live == 0) return 0;
    k = std::min(k, kMaxQuery);
    uint32_t ids[kMaxQuery];
    float d2[kMaxQuery];
    nanoflann::KNNResultSet<float, uint32_t> result(k);
    result.init(ids, d2);
    const float query[3] = {p.x, p.y, p.z};
    m_tree->index.findNeighbors(result, query, nanoflann::SearchParams());
    size_t n = result.size();
    for (size_t i = 0; i < n; ++i) {
        slots[i] = m_slotOfPoint[ids[i]];
        if (distancesSquared) distancesSquared[i] = d2[i];
    }
    return n;
}

}  // namespace viscache

#pragma GCC diagnostic pop
