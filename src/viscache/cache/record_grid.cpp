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
    m_lists.resize(size_t(m_dims[0]) * m_dims[1] * m_dims[2] * 6);
    tbb::parallel_for(0, m_dims[2], [&](int z) {
        for (int y = 0; y < m_dims[1]; ++y)
            for (int x = 0; x < m_dims[0]; ++x) fillCell(cache, x, y, z);
    });
}

void RecordGrid::fillCell(const VisibilityCache& cache, int x, int y, int z) {
    Vec3 centre = m_lo + Vec3(float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f) * m_cell;
    size_t cell = (size_t(z) * m_dims[1] + y) * m_dims[0] + x;
    // Candidates for any point of the cell: the spatially nearest records to its centre,
    // ranked by w for each bin's normal; records out of a cell's reach rank low anyway.
    uint32_t near[RecordIndex::kMaxQuery];
    size_t found = cache.nearest(centre, 32, near);
    for (int bin = 0; bin < 6; ++bin) {
        CandidateList& list = m_lists[cell * 6 + bin];
        // Unused entries get a zero normal: their w is 0 without a branch in the query.
        list = CandidateList{};
        for (int i = 0; i < kGridCandidates; ++i) {
            list.slot[i] = kInvalidId;
            list.serial[i] = 0;
            list.px[i] = list.py[i] = list.pz[i] = 0.0f;
            list.nx[i] = list.ny[i] = list.nz[i] = 0.0f;
        }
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
            list.serial[i] = r.serial;
            list.px[i] = r.p.x, list.py[i] = r.p.y, list.pz[i] = r.p.z;
            list.nx[i] = r.n.x, list.ny[i] = r.n.y, list.nz[i] = r.n.z;
            list.count = uint32_t(i + 1);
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
                                   uint32_t* slots, float* weights, Vec3* positions,
                                   Vec3* normals, uint32_t* serials) const {
    (void)cache;
    const CandidateList& list = candidates(p, n);
    // w (SPEC 4) for all candidates at once, from the copies the list holds.
    float w[kGridCandidates];
    const float invScale = 1.0f / m_scale;
    for (int i = 0; i < kGridCandidates; ++i)
        w[i] = queryWeight(p, n, Vec3(list.px[i], list.py[i], list.pz[i]),
                           Vec3(list.nx[i], list.ny[i], list.nz[i]), invScale);
    size_t count = 0;
    int index[kGridCandidates];
    for (int i = 0; i < kGridCandidates; ++i) count = insertByWeight(w[i], i, count, k, weights, index);
    for (size_t j = 0; j < count; ++j) {
        const int i = index[j];
        slots[j] = list.slot[i];
        if (positions) positions[j] = Vec3(list.px[i], list.py[i], list.pz[i]);
        if (normals) normals[j] = Vec3(list.nx[i], list.ny[i], list.nz[i]);
        if (serials) serials[j] = list.serial[i];
    }
    return count;
}

}  // namespace viscache
