#pragma once
// Spatial index of record positions for k-nearest queries (nanoflann's dynamic k-d tree:
// insertions and lazy removals without rebuilding the whole tree, paper 3.3 "update kd-tree").

#include <cstdint>
#include <memory>
#include <vector>

#include "viscache/util/math.h"

namespace viscache {

/// k-nearest-neighbour index over the live records' positions.
class RecordIndex {
public:
    /// `expectedPoints` sizes the tree forest (insertions over the cache's lifetime).
    explicit RecordIndex(size_t expectedPoints = 1u << 20);
    ~RecordIndex();
    RecordIndex(const RecordIndex&) = delete;
    RecordIndex& operator=(const RecordIndex&) = delete;

    /// Adds the record in `slot` at `p`; returns the point id to pass to remove().
    uint32_t insert(uint32_t slot, Vec3 p);
    /// Removes a point (lazily: the tree skips it from now on).
    void remove(uint32_t pointId);
    /// The most neighbours one query returns.
    static constexpr size_t kMaxQuery = 64;
    /// Up to `k` (at most kMaxQuery) nearest live records to `p`, closest first: their slots and squared distances.
    size_t nearest(Vec3 p, size_t k, uint32_t* slots, float* distancesSquared) const;
    /// Number of live points.
    size_t size() const { return m_live; }

    /// Point cloud as nanoflann's dataset adaptor expects it (public for the adaptor only).
    struct Cloud {
        std::vector<Vec3> points;
        size_t kdtree_get_point_count() const { return points.size(); }
        float kdtree_get_pt(size_t i, size_t dim) const { return points[i][int(dim)]; }
        template <class BBox>
        bool kdtree_get_bbox(BBox&) const { return false; }
    };

private:
    struct Tree;
    Cloud m_cloud;
    std::vector<uint32_t> m_slotOfPoint;
    std::unique_ptr<Tree> m_tree;
    size_t m_live = 0;
};

}  // namespace viscache
