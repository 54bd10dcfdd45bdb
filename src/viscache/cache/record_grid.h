#pragma once
// Constant-time candidate lookup for "the records with the highest w near a point" in the
// renderer's inner loop, where a k-d tree query (microseconds) would cost more than the Embree
// ray the cache replaces. A uniform grid over the records' bounds keeps, per cell and per
// normal direction (the 6 axis directions), the records with the highest w at the cell centre;
// a query evaluates w exactly for that short list only.

#include <array>
#include <cstdint>
#include <vector>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Candidates kept per cell and normal bin.
inline constexpr int kGridCandidates = 4;

/// The candidates of one cell and normal bin, with their positions and normals copied in
/// (structure of arrays): ranking them reads one contiguous block instead of eight records.
struct CandidateList {
    uint32_t slot[kGridCandidates];
    uint32_t serial[kGridCandidates];  ///< Record::serial when copied: detects a reused slot
    float px[kGridCandidates], py[kGridCandidates], pz[kGridCandidates];
    float nx[kGridCandidates], ny[kGridCandidates], nz[kGridCandidates];
    uint32_t count = 0;
};

/// Grid of precomputed record candidates. It copies record positions: after the cache
/// changes, update the cells around every record removed or added (updateAround) or rebuild
/// it. A list may still name a slot that was reused farther away; callers compare the
/// serial the list holds with the record's (candidateIsCurrent).
class RecordGrid {
public:
    /// Builds the grid over the live records of `cache`, with cells of about `cellScale` times
    /// the cache's scale s.
    explicit RecordGrid(const VisibilityCache& cache, float cellScale = 1.0f);

    /// Recomputes the candidate lists of the cells within `radius` cells of `p` (call for
    /// every record added or removed by a refinement step).
    void updateAround(const VisibilityCache& cache, Vec3 p, int radius = 2);
    /// True if `slot` still holds the record with `serial` (the list's copy is current).
    static bool candidateIsCurrent(const VisibilityCache& cache, uint32_t slot, uint32_t serial) {
        return cache.alive(slot) && cache.record(slot).serial == serial;
    }

    /// The candidates for a query at p with normal n.
    const CandidateList& candidates(Vec3 p, Vec3 n) const {
        return m_lists[cellOf(p) * 6 + normalBin(n)];
    }

    /// Starts loading the candidates for (p, n) into the cache (batched queries).
    void prefetch(Vec3 p, Vec3 n) const {
        const char* list = reinterpret_cast<const char*>(&m_lists[cellOf(p) * 6 + normalBin(n)]);
        for (size_t b = 0; b < sizeof(CandidateList); b += 64) __builtin_prefetch(list + b);
    }

    /// Up to `k` (<= kGridCandidates) candidates with the highest w at (p, n), highest first:
    /// their slots, weights and (optional) the records' positions and normals as the grid
    /// holds them, so callers need not touch the records.
    size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k,
                           uint32_t* slots, float* weights, Vec3* positions = nullptr,
                           Vec3* normals = nullptr, uint32_t* serials = nullptr) const;

    size_t cellCount() const { return m_lists.size() / 6; }

private:
    static int normalBin(Vec3 n) {
        float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
        if (ax >= ay && ax >= az) return n.x >= 0 ? 0 : 1;
        if (ay >= az) return n.y >= 0 ? 2 : 3;
        return n.z >= 0 ? 4 : 5;
    }
    size_t cellOf(Vec3 p) const {
        int x = clamp(int((p.x - m_lo.x) * m_invCell), 0, m_dims[0] - 1);
        int y = clamp(int((p.y - m_lo.y) * m_invCell), 0, m_dims[1] - 1);
        int z = clamp(int((p.z - m_lo.z) * m_invCell), 0, m_dims[2] - 1);
        return (size_t(z) * m_dims[1] + y) * m_dims[0] + x;
    }
    void fillCell(const VisibilityCache& cache, int x, int y, int z);

    Vec3 m_lo;
    float m_cell = 1.0f, m_invCell = 1.0f;
    int m_dims[3] = {1, 1, 1};
    std::vector<CandidateList> m_lists;
    float m_scale = 1.0f;
};

}  // namespace viscache
