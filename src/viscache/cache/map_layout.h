#pragma once
// Which texels of an R x R paraboloid map are stored: only those whose centre lies in the
// unit disc (about 79%), packed row by row, with the rows' extents kept for O(1) indexing.

#include <cstdint>
#include <vector>

#include "viscache/cache/paraboloid.h"

namespace viscache {

/// Packed layout of the disc texels of an R x R paraboloid map.
class MapLayout {
public:
    /// The stored texels of one row: [begin, end) in x, the first at packed index `offset`
    /// (begin >= 0 and end <= R; empty rows have end <= begin).
    struct Row {
        int begin = 0, end = 0;
        uint32_t offset = 0;
    };

    explicit MapLayout(int resolution = 128);

    /// texelCount() of the layout of `resolution` (2..4096), without building it: a header
    /// of a few bytes can name any resolution, and a layout of 4096 costs 16M texel tests
    /// and 130 MB, so cache files are checked against this first.
    static uint32_t texelCountFor(int resolution);

    int resolution() const { return m_resolution; }
    /// Number of stored texels per map.
    uint32_t texelCount() const { return m_texelCount; }
    /// Packed index of texel (ix, iy), or -1 if it lies outside the disc.
    int32_t index(int ix, int iy) const {
        const Row& r = m_rows[iy];
        return ix >= r.begin && ix < r.end ? int32_t(r.offset + uint32_t(ix - r.begin)) : -1;
    }
    /// Packed index of the texel holding local direction d (d.z >= 0). Directions just
    /// inside the rim whose texel centre lies outside the disc get the nearest stored texel
    /// of the same row, so every captured direction has a texel.
    int32_t indexOf(Vec3 d) const {
        int ix, iy;
        paraboloid::texelOf(d, m_resolution, &ix, &iy);
        const Row& r = m_rows[iy];
        if (r.end <= r.begin) return -1;
        return int32_t(r.offset + uint32_t(clamp(ix, r.begin, r.end - 1) - r.begin));
    }
    /// Row iy (0 <= iy < R).
    const Row& row(int iy) const { return m_rows[iy]; }
    /// The texel holding local direction d (d.z >= 0) as indexOf picks it, as coordinates:
    /// false for none (an empty row).
    bool nearestTexel(Vec3 d, int* ix, int* iy) const {
        paraboloid::texelOf(d, m_resolution, ix, iy);
        const Row& r = m_rows[*iy];
        if (r.end <= r.begin) return false;
        *ix = *ix < r.begin ? r.begin : *ix >= r.end ? r.end - 1 : *ix;
        return true;
    }

    /// Side of a padded square map (the distance copies visibility queries read): the R x R
    /// texels with a border of one, so that a 2x2 lookup anywhere in the disc needs no
    /// bounds and vector lanes can gather it.
    int paddedSide() const { return m_resolution + 2; }
    /// Entries of a padded map.
    uint32_t paddedCount() const { return uint32_t(paddedSide()) * uint32_t(paddedSide()); }
    /// Entry of texel (ix, iy) in a padded map, for -1 <= ix, iy <= R.
    uint32_t paddedIndex(int ix, int iy) const {
        return uint32_t(iy + 1) * uint32_t(paddedSide()) + uint32_t(ix + 1);
    }
    /// Entry in a padded map of packed texel i.
    uint32_t paddedOf(uint32_t i) const {
        int ix, iy;
        texel(i, &ix, &iy);
        return paddedIndex(ix, iy);
    }
    /// The texel (ix, iy) stored at packed index i, in the order maps are rendered.
    void texel(uint32_t i, int* ix, int* iy) const {
        *ix = m_texels[i] & 0xffff;
        *iy = m_texels[i] >> 16;
    }
    /// Packed indices in 4x4 tiles, so consecutive rays of a map are coherent for Embree.
    const std::vector<uint32_t>& renderOrder() const { return m_renderOrder; }

private:
    int m_resolution;
    uint32_t m_texelCount = 0;
    std::vector<Row> m_rows;
    std::vector<uint32_t> m_texels;  // packed index -> (iy << 16) | ix
    std::vector<uint32_t> m_renderOrder;
};

}  // namespace viscache
