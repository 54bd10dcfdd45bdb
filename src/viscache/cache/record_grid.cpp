#include "viscache/cache/record_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "viscache/cache/neighbours.h"

namespace viscache {

namespace {

const Vec3 kBinNormals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
// At most this many cells per axis: a degenerate scale must not allocate without bound.
constexpr int kMaxCellsPerAxis = 256;

}  // namespace

RecordGrid::RecordGrid(const VisibilityCache& cache, float cellScale) {
    Vec3 lo(kInfinity, kInfinity, kInfinity), hi = -lo;
    for (uint32_t s : cache.liveSlots()) {
        lo = min(lo, cache.record(s).p);
        hi = max(hi, cache.record(s).p);
    }
    if (lo.x > hi.x) lo = hi = Vec3();
    Vec3 extent = hi - lo;
    float largest = std::max({extent.x, extent.y, extent.z, 1e-6f});
    m_cell = std::max(cellScale * cache.scale(), largest / float(kMaxCellsPerAxis));
    m_invCell = 1.0f / m_cell;
    m_scale = cache.scale();
    m_lo = lo;
    for (int a = 0; a < 3; ++a) m_dims[a] = std::max(1, int(extent[a] * m_invCell) + 1);
    // In huge pages, like the maps: random lookups in megabytes of lists would otherwise
    // miss the TLB as often as the cache.
    m_lists = LargeArray<CandidateList>(size_t(m_dims[0]) * m_dims[1] * m_dims[2] * 6);
    tbb::parallel_for(0, m_dims[2], [&](int z) {
        for (int y = 0; y < m_dims[1]; ++y)
            for (int x = 0; x < m_dims[0]; ++x) fillCell(cache, x, y, z);
    });
}

void RecordGrid::fillCell(const VisibilityCache& cache, int x, int y, int z) {
    const Vec3 centre = cellCentre(x, y, z);
    size_t cell = (size_t(z) * m_dims[1] + y) * m_dims[0] + x;
    // Candidates for any point of the cell: the spatially nearest records to its centre,
    // ranked by w for each bin's normal; records out of a cell's reach rank low anyway.
    uint32_t near[RecordIndex::kMaxQuery];
    size_t found = cache.nearest(centre, 32, near);
    const float step = m_cell / kOffsetSteps;
    for (int bin = 0; bin < 6; ++bin) {
        CandidateList& list = m_lists[cell * 6 + bin];
        // Unused entries get a zero normal: their w is 0 without a branch in the query.
        list = CandidateList{};
        for (int i = 0; i < kGridCandidates; ++i) list.slot[i] = kInvalidId;
        std::pair<float, uint32_t> ranked[RecordIndex::kMaxQuery];
        size_t n = 0;
        for (size_t i = 0; i < found; ++i) {
            const Record& r = cache.record(near[i]);
            // Orientation alone decides whether a record can serve normals of this bin; the
            // spatial factor uses the distance to the cell centre.
            float orientation = std::max(0.0f, dot(r.n, kBinNormals[bin]));
            if (orientation <= 0.2f) continue;
            float d = distance(r.p, centre);
            ranked[n++] = {orientation / (1.0f + d / cache.scale()), near[i]};
        }
        std::sort(ranked, ranked + n, [](const auto& a, const auto& b) { return a.first > b.first; });
        for (size_t i = 0; i < std::min<size_t>(n, kGridCandidates); ++i) {
            const Record& r = cache.record(ranked[i].second);
            list.slot[i] = ranked[i].second;
            list.serial[i] = uint16_t(r.serial);
            for (int a = 0; a < 3; ++a) {
                list.offset[i][a] =
                    int16_t(clamp(std::lround((r.p[a] - centre[a]) / step), -32767l, 32767l));
                list.normal[i][a] = int8_t(std::lround(clamp(r.n[a], -1.0f, 1.0f) * 127.0f));
            }
        }
    }
}

void RecordGrid::updateAround(const VisibilityCache& cache, Vec3 p, int radius) {
    int cx = clamp(int((p.x - m_lo.x) * m_invCell), 0, m_dims[0] - 1);
    int cy = clamp(int((p.y - m_lo.y) * m_invCell), 0, m_dims[1] - 1);
    int cz = clamp(int((p.z - m_lo.z) * m_invCell), 0, m_dims[2] - 1);
    for (int z = std::max(0, cz - radius); z <= std::min(m_dims[2] - 1, cz + radius); ++z)
        for (int y = std::max(0, cy - radius); y <= std::min(m_dims[1] - 1, cy + radius); ++y)
            for (int x = std::max(0, cx - radius); x <= std::min(m_dims[0] - 1, cx + radius); ++x)
                fillCell(cache, x, y, z);
}

size_t RecordGrid::weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k,
                                   uint32_t* slots, float* weights, Vec3* normals,
                                   uint32_t* serials) const {
    (void)cache;
    Vec3 centre;
    const CandidateList& list = m_lists[cellOf(p, &centre) * 6 + normalBin(n)];
    // w (SPEC 4) for all candidates at once, from the copies the list holds.
    float w[kGridCandidates];
    Vec3 recordN[kGridCandidates];
    const float invScale = 1.0f / m_scale, step = m_cell / kOffsetSteps;
    for (int i = 0; i < kGridCandidates; ++i) {
        Vec3 recordP =
            centre + Vec3(list.offset[i][0], list.offset[i][1], list.offset[i][2]) * step;
        recordN[i] =
            Vec3(list.normal[i][0], list.normal[i][1], list.normal[i][2]) * (1.0f / 127.0f);
        w[i] = queryWeight(p, n, recordP, recordN[i], invScale);
    }
    size_t count = 0;
    int index[kGridCandidates];
    for (int i = 0; i < kGridCandidates; ++i) count = insertByWeight(w[i], i, count, k, weights, index);
    for (size_t j = 0; j < count; ++j) {
        const int i = index[j];
        slots[j] = list.slot[i];
        if (normals) normals[j] = recordN[i];
        if (serials) serials[j] = list.serial[i];
    }
    return count;
}

}  // namespace viscache
