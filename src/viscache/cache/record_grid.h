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
#include "viscache/util/large_array.h"

namespace viscache {

/// Candidates kept per cell and normal bin.
inline constexpr int kGridCandidates = 4;

/// The candidates of one cell and normal bin, with their positions and normals copied in,
/// quantised so that the list is one cache line: ranking them is one memory access instead
/// of four records'. The copies only rank candidates; callers read the exact position and
/// frame from the chosen record.
struct alignas(64) CandidateList {
    uint32_t slot[kGridCandidates];
    uint16_t serial[kGridCandidates];  ///< low bits of Record::serial: detects a reused slot
    /// Record position minus the cell centre, in units of the cell size / kOffsetSteps, axis
    /// by axis (offset[axis][candidate]: the query's loop over candidates vectorises).
    int16_t offset[3][kGridCandidates];
    int8_t normal[3][kGridCandidates];  ///< unit normal times 127; zero for unused entries
};
static_assert(sizeof(CandidateList) == 64);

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
        return cache.alive(slot) && uint16_t(cache.record(slot).serial) == uint16_t(serial);
    }
    /// Offsets are stored in steps of the cell size / kOffsetSteps (about a thousandth of the
    /// scale s), up to 128 cells from the centre.
    static constexpr float kOffsetSteps = 256.0f;

    /// Up to `k` (<= kGridCandidates) candidates with the highest w at (p, n), highest first:
    /// their slots, weights and (optional) the records' normals as the grid holds them
    /// (quantised) and the serials to check candidateIsCurrent with.
    size_t weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k, uint32_t* slots,
                           float* weights, Vec3* normals = nullptr,
                           uint32_t* serials = nullptr) const;

    /// Candidates the pick below chooses among: as many as a query's records (SPEC 7).
    static constexpr int kPicked = 3;
    /// A `behindSlope` for pick that leaves no candidate out: no point lies farther behind
    /// a record's plane than its distance from the record (2, not 1: the grid's rounded
    /// normals may be a little longer than unit).
    static constexpr float kEitherSide = 2.0f;
    /// Picks one of the kPicked candidates with the highest w at (p, n) whose hemisphere holds
    /// `dir`, with probability proportional to w, by `u` in [0, 1): weightedNearest and the
    /// choice in one pass over the list. False if no such candidate has w > 0.
    /// A candidate whose tangent plane p lies behind by more than `behindSlope` times its
    /// distance is left out as well: from under a sheet, say, the record above it shows a
    /// view that p does not have (PathExtender's checked snaps).
    bool pick(Vec3 p, Vec3 n, Vec3 dir, float u, uint32_t* slot, uint32_t* serial,
              float behindSlope = kEitherSide) const;
    /// pick's arguments, for pickBatch.
    struct PickQuery {
        Vec3 p, n, dir;
        float u;
    };
    /// pick for `count` queries at once, their arithmetic in vector lanes (one query a lane,
    /// grid_pick_lanes.cpp): the same choices bit for bit, where pick's one query at a time
    /// is a long chain of dependent operations. It requests the queries' candidate lists
    /// itself, once it has located them. slot[i] is kInvalidId where pick returns false;
    /// `behindSlope` is pick's.
    void pickBatch(const PickQuery* queries, size_t count, uint32_t* slot, uint32_t* serial,
                   float behindSlope = kEitherSide) const;

    size_t cellCount() const { return m_lists.size() / 6; }

private:
    /// 0..5 for the axis directions +x, -x, +y, -y, +z, -z nearest n. Without branches:
    /// path vertices' normals are random, and mispredicted jumps cost more than the selects.
    static int normalBin(Vec3 n) {
        float ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
        const int isX = int(ax >= ay) & int(ax >= az);
        const int isY = (isX ^ 1) & int(ay >= az);
        const int isZ = (isX | isY) ^ 1;
        // The sign of the chosen component as integer masks: a conditional choice of the
        // component itself compiles to jumps.
        const int negative = (isX & int(n.x < 0.0f)) | (isY & int(n.y < 0.0f)) |
                             (isZ & int(n.z < 0.0f));
        return 2 * (isY + 2 * isZ) + negative;
    }
    size_t cellOf(Vec3 p, Vec3* centre = nullptr) const {
        int x = clamp(int((p.x - m_lo.x) * m_invCell), 0, m_dims[0] - 1);
        int y = clamp(int((p.y - m_lo.y) * m_invCell), 0, m_dims[1] - 1);
        int z = clamp(int((p.z - m_lo.z) * m_invCell), 0, m_dims[2] - 1);
        if (centre) *centre = cellCentre(x, y, z);
        return (size_t(z) * m_dims[1] + y) * m_dims[0] + x;
    }
    Vec3 cellCentre(int x, int y, int z) const {
        return m_lo + Vec3(float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f) * m_cell;
    }
    void fillCell(const VisibilityCache& cache, int x, int y, int z);
    struct CandidateLanes;
    /// w of each candidate of `list` (of the cell at `centre`) for (p, n), and their normals.
    [[gnu::always_inline]] inline CandidateLanes laneWeights(const CandidateList& list, Vec3 centre,
                                                             Vec3 p, Vec3 n) const;

    Vec3 m_lo;
    float m_cell = 1.0f, m_invCell = 1.0f;
    int m_dims[3] = {1, 1, 1};
    LargeArray<CandidateList> m_lists;
    float m_invScale = 1.0f;  // 1 / the cache's scale s
};

}  // namespace viscache
