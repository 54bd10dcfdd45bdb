#include "viscache/cache/map_layout.h"

#include "viscache/util/error.h"

namespace viscache {

MapLayout::MapLayout(int resolution) : m_resolution(resolution), m_rows(size_t(resolution)) {
    if (resolution < 2 || resolution > 4096)
        throw Error("map resolution must be between 2 and 4096, got " + std::to_string(resolution));
    for (int iy = 0; iy < resolution; ++iy) {
        Row& row = m_rows[iy];
        row.offset = m_texelCount;
        row.begin = resolution;
        row.end = 0;
        for (int ix = 0; ix < resolution; ++ix)
            if (paraboloid::texelInDisc(ix, iy, resolution)) {
                row.begin = std::min(row.begin, ix);
                row.end = ix + 1;
            }
        if (row.end <= row.begin) row.begin = row.end = 0;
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
