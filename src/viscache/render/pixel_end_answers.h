#pragma once
// Instant radiosity's visibility from the pixels' end (`ir --vpl-visibility cache`), for the
// VPLs that none of their own records sees: such a record sees the room from the far side of
// whatever hides the VPL from it, and its answers for the pixels let light through.

#include <cstdint>
#include <vector>

#include "viscache/cache/query.h"
#include "viscache/render/vpl.h"

namespace viscache {

class RecordGrid;

/// The frame's VPLs that none of their assigned records sees (recordSees below 0.5 from
/// each, or no records), as structure of arrays: the targets of the pixels' records.
struct UnseenVpls {
    std::vector<float> x, y, z, nx, ny, nz;      ///< positions and geometric normals
    std::vector<int32_t> index;                  ///< per VPL: its index here, -1 if seen
    int count() const { return int(x.size()); }  ///< how many

    /// Lists VPL i (at p, geometric normal n) as unseen.
    void add(size_t i, Vec3 p, Vec3 n) {
        index[i] = int32_t(x.size());
        x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
        nx.push_back(n.x), ny.push_back(n.y), nz.push_back(n.z);
    }

    /// Finds them among the frame's VPLs (VPL i was assigned records[i]).
    void find(const VisibilityCache& cache, const std::vector<Vpl>& vpls,
              const std::vector<AssignedRecords>& records);
};

/// One tile's answers from its pixels' end: each pixel's own record (the highest w,
/// assignRecords for the pixel) and every such record's answer towards every unseen VPL
/// (mapSeesBatch with the VPLs as targets; the tile's pixels share their records). Only
/// the VPLs that may light some pixel of the record are looked up: behind the record's
/// plane the map answers -1 anyway, and where all its pixels lie behind the VPL's surface
/// (their G is 0) any answer does.
struct PixelEndAnswers {
    /// Per pixel (padded): its record's index in `slots`, slots.size() for none (whose
    /// answer is -1).
    std::vector<int32_t> record;
    std::vector<uint32_t> slots;  ///< the distinct records, ascending
    /// Per unseen VPL, the answers of `slots` and a -1 after them; -1 also where none of
    /// the record's pixels can be lit by the VPL.
    std::vector<float> answers;
    /// Per pixel: the lit pairs its record answered (pixelEndVisibility counts them), the
    /// record's utility (SPEC 5: weight 1, the only record asked).
    std::vector<float> answered;

    /// The tile's `count` pixels at (px, py, pz)[i] with geometric normals (gx, gy, gz)[i];
    /// `record` and `answered` are padded to `padded` entries without records.
    void compute(const VisibilityCache& cache, const RecordGrid& grid, const UnseenVpls& unseen,
                 const float* px, const float* py, const float* pz, const float* gx,
                 const float* gy, const float* gz, int count, int padded);

    /// Unseen VPL u's answers, indexed by `record` (pixelEndVisibility's `answers`).
    const float* answersFor(int u) const { return &answers[size_t(u) * (slots.size() + 1)]; }
    /// Adds each record's answered pairs to its utility.
    void creditUtility(VisibilityCache& cache);

private:
    /// The pixels' own records: record, slots, and how far each slot's pixels lie from it.
    void assignPixels(const VisibilityCache& cache, const RecordGrid& grid, const float* px,
                      const float* py, const float* pz, const float* gx, const float* gy,
                      const float* gz, int count, int padded);
    /// Slot s's answers towards the unseen VPLs that may light its pixels.
    void answerSlot(const VisibilityCache& cache, const UnseenVpls& unseen, size_t s);

    std::vector<uint32_t> m_pixelSlot;
    std::vector<float> m_reach;    // per slot: the farthest of its pixels from the record
    std::vector<int32_t> m_asked;  // one slot's VPLs to look up, and their targets
    std::vector<float> m_x, m_y, m_z, m_nx, m_ny, m_nz, m_out;
    std::vector<float> m_credit;
};

}  // namespace viscache
