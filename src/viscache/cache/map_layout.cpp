#include "viscache/cache/map_layout.h"

#include "viscache/util/error.h"

namespace viscache {

namespace {

/// Texels [begin, end) of row iy lie in the disc (begin = end = 0 for an empty row). The
/// disc's rows are intervals, so the ends are searched from the row's two sides.
void rowExtent(int iy, int resolution, int& begin, int& end) {
    begin = 0;
    while (begin < resolution && !paraboloid::texelInDisc(begin, iy, resolution)) ++begin;
    end = resolution;
    while (end > begin && !paraboloid::texelInDisc(end - 1, iy, resolution)) --end;
    if (end <= begin) begin = end = 0;
}

}  // namespace

uint32_t MapLayout::texelCountFor(int resolution) {
    if (resolution < 2 || resolution > 4096)
        throw Error("map resolution must be between 2 and 4096, got " + std::to_string(resolution));
    uint32_t count = 0;
    for (int iy = 0; iy < resolution; ++iy) {
        int begin, end;
        rowExtent(iy, resolution, begin, end);
        count += uint32_t(end - begin);
    }
    return count;
}

MapLayout::MapLayout(int resolution) : m_resolution(resolution), m_rows(size_t(resolution)) {
    if (resolution < 2 || resolution > 4096)
        throw Error("map resolution must be between 2 and 4096, got " + std::to_string(resolution));
    for (int iy = 0; iy < resolution; ++iy) {
        Row& row = m_rows[iy];
        row.offset = m_texelCount;
        rowExtent(iy, resolution, row.begin, row.end);
        for (int ix = row.begin; ix < row.end; ++ix) m_texels.push_back((uint32_t(iy) << 16) | uint32_t(ix));
        m_texelCount += uint32_t(row.end - row.begin);
    }
    m_renderOrder.reserve(m_texelCount);
    for (int ty = 0; ty < resolution; ty += 4)
        for (int tx = 0; tx < resolution; tx += 4)
            for (int iy = ty; iy < std::min(ty + 4, resolution); ++iy)
                for (int ix = tx; ix < std::min(tx + 4, resolution); ++ix)
                    if (int32_t i = index(ix, iy); i >= 0) m_renderOrder.push_back(uint32_t(i));
}

}  // namespace viscache
