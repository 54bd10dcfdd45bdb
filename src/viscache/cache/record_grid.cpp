#include "viscache/cache/record_grid.h"

#include <emmintrin.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "viscache/cache/grid_pick_lanes.h"
#include "viscache/cache/neighbours.h"
#include "viscache/util/lanes.h"

namespace viscache {

namespace {

const Vec3 kBinNormals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
// At most this many cells per axis: a degenerate scale must not allocate without bound.
constexpr int kMaxCellsPerAxis = 256;
// pickLanes gathers a list's words by 32-bit indices: every word of the largest grid must
// have one.
static_assert(double(kMaxCellsPerAxis + 1) * (kMaxCellsPerAxis + 1) * (kMaxCellsPerAxis + 1) * 6 *
                  (sizeof(CandidateList) / 4) <
              double(INT32_MAX));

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
    m_invScale = 1.0f / cache.scale();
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
                list.offset[a][i] =
                    int16_t(clamp(std::lround((r.p[a] - centre[a]) / step), -32767l, 32767l));
                list.normal[a][i] = int8_t(std::lround(clamp(r.n[a], -1.0f, 1.0f) * 127.0f));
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

namespace {

// Four lanes, one per candidate (util/lanes.h).
static_assert(kGridCandidates == kLanes, "one lane per candidate");

// Sign extension by unpacking and arithmetic shifts: SSE2 has no packed conversion from
// 16- or 8-bit integers, and GCC converts vector-extension lanes one scalar at a time.
Lanes toLanes(const int16_t* values) {
    __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(values));
    v = _mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16);
    return (Lanes)_mm_cvtepi32_ps(v);
}
Lanes toLanes(const int8_t* values) {
    int32_t packed;
    std::memcpy(&packed, values, sizeof packed);
    __m128i v = _mm_cvtsi32_si128(packed);
    v = _mm_unpacklo_epi8(v, v);
    v = _mm_srai_epi32(_mm_unpacklo_epi16(v, v), 24);
    return (Lanes)_mm_cvtepi32_ps(v);
}

}  // namespace

/// w of the four candidates of a list and their (quantised) normals, lane by lane.
struct RecordGrid::CandidateLanes {
    Lanes w, nx, ny, nz;
    Lanes distance, behind;  // from p, and p's depth behind the candidate's plane
};

RecordGrid::CandidateLanes RecordGrid::laneWeights(const CandidateList& list, Vec3 centre, Vec3 p,
                                                   Vec3 n) const {
    // w (SPEC 4, as queryWeight up to rounding) for the candidates in four lanes, from the
    // copies the list holds: no branches, no calls and one division, instead of four
    // dependent chains of square roots and divisions.
    const float step = m_cell / kOffsetSteps, unit = 1.0f / 127.0f;
    const Vec3 origin = centre - p;  // candidate offset from p = origin + offset * step
    const Lanes ox = splat(origin.x) + toLanes(list.offset[0]) * step;
    const Lanes oy = splat(origin.y) + toLanes(list.offset[1]) * step;
    const Lanes oz = splat(origin.z) + toLanes(list.offset[2]) * step;
    CandidateLanes out;
    out.nx = toLanes(list.normal[0]) * unit;
    out.ny = toLanes(list.normal[1]) * unit;
    out.nz = toLanes(list.normal[2]) * unit;
    static_assert(kOrientationExponent == 4, "the lanes below raise the orientation to the 4th");
    const Lanes d = (Lanes)_mm_sqrt_ps((__m128)(ox * ox + oy * oy + oz * oz));
    Lanes c = out.nx * n.x + out.ny * n.y + out.nz * n.z;
    c = select(c > 0.0f, c, splat(0.0f));
    const Lanes c2 = c * c;
    const Lanes signedAlong = ox * n.x + oy * n.y + oz * n.z;
    const Lanes along = select(signedAlong < 0.0f, -signedAlong, signedAlong);
    // surfaceOffset * spatial = (1 - min(along / d, 1)) / (1 + d / s)
    //                         = (d - min(along, d)) / (d (1 + d / s)), one division.
    // At the record itself (d = 0) the offset is 0: both factors are 1, as queryWeight has them.
    const LaneMasks apart = d * m_invScale > 1e-6f;
    const Lanes num = d - select(along < d, along, d);
    const Lanes den = d * (1.0f + d * m_invScale);
    const Lanes factors = select(apart, num / select(apart, den, splat(1.0f)), splat(1.0f));
    out.w = c2 * c2 * factors;
    out.distance = d;
    out.behind = ox * out.nx + oy * out.ny + oz * out.nz;
    return out;
}

namespace {

/// Place of each candidate when ranked by w, highest first, ties in list order (as
/// insertByWeight ranks them), as lanes and without branches: a path vertex's candidates
/// are in random order, and branches on their ranks would mostly be mispredicted.
LaneMasks laneRanks(Lanes w) {
    const LaneMasks lane = {0, 1, 2, 3};
    LaneMasks rank = {0, 0, 0, 0};
    for (int j = 0; j < kGridCandidates; ++j) {
        const Lanes wj = splat(w[j]);
        const LaneMasks jj = {j, j, j, j};
        rank -= (wj > w) | ((wj == w) & (jj < lane));
    }
    return rank;
}

}  // namespace

size_t RecordGrid::weightedNearest(const VisibilityCache& cache, Vec3 p, Vec3 n, size_t k,
                                   uint32_t* slots, float* weights, Vec3* normals,
                                   uint32_t* serials) const {
    (void)cache;
    Vec3 centre;
    const CandidateList& list = m_lists[cellOf(p, &centre) * 6 + normalBin(n)];
    const CandidateLanes lanes = laneWeights(list, centre, p, n);
    const LaneMasks ranks = laneRanks(lanes.w);
    size_t count = 0;
    for (int i = 0; i < kGridCandidates; ++i) {
        const int rank = ranks[i];
        if (!(lanes.w[i] > 0.0f) || size_t(rank) >= k) continue;
        ++count;
        weights[rank] = lanes.w[i];
        slots[rank] = list.slot[i];
        if (normals) normals[rank] = Vec3(lanes.nx[i], lanes.ny[i], lanes.nz[i]);
        if (serials) serials[rank] = list.serial[i];
    }
    return count;
}

bool RecordGrid::pick(Vec3 p, Vec3 n, Vec3 dir, float u, uint32_t* slot, uint32_t* serial,
                      float behindSlope) const {
    Vec3 centre;
    const CandidateList& list = m_lists[cellOf(p, &centre) * 6 + normalBin(n)];
    const CandidateLanes lanes = laneWeights(list, centre, p, n);
    // The kPicked highest, and only those whose hemisphere holds dir and whose plane p is
    // not behind, as masks over the lanes.
    const Lanes weights = lanes.w;
    const LaneMasks rank = laneRanks(weights);
    const Lanes faces = lanes.nx * dir.x + lanes.ny * dir.y + lanes.nz * dir.z;
    const LaneMasks keep = (rank < kPicked) & (faces >= 0.0f) & (weights > 0.0f) &
                           (lanes.behind <= lanes.distance * behindSlope);
    const Lanes e = (Lanes)((LaneMasks)weights & keep);
    // Running sums before each lane: {0, e0, e0 + e1, e0 + e1 + e2} up to rounding.
    const Lanes zero = splat(0.0f);
    const Lanes previous = __builtin_shufflevector(zero, e, 0, 4, 5, 6);        // {0, e0, e1, e2}
    const Lanes pairs = previous + __builtin_shufflevector(zero, previous, 0, 4, 5, 6);
    const Lanes before = pairs + __builtin_shufflevector(zero, pairs, 0, 1, 4, 5);
    const float total = before[3] + e[3];
    if (!(total > 0.0f)) return false;
    // The candidate whose interval [before, before + e) of the running sum holds u * total:
    // the last kept lane starting at or below it. The first kept lane starts at exactly 0,
    // so with the target clamped at 0 (also for a NaN u) there is one and bits != 0.
    const float scaled = u * total;
    const float target = scaled > 0.0f ? scaled : 0.0f;
    const LaneMasks holds = (e > 0.0f) & (before <= target);
    const int bits = (holds[0] & 1) | (holds[1] & 2) | (holds[2] & 4) | (holds[3] & 8);
    const int chosen = 31 - __builtin_clz(unsigned(bits));
    *slot = list.slot[chosen];
    *serial = list.serial[chosen];
    return true;
}

void RecordGrid::pickBatch(const PickQuery* queries, size_t count, uint32_t* slot,
                           uint32_t* serial, float behindSlope) const {
    GridPickBatch batch;
    alignas(64) int32_t chosen[GridPickBatch::kMax];
    constexpr int kPad = GridPickBatch::kLanePadding;
    static_assert(GridPickBatch::kMax % kPad == 0);
    for (size_t begin = 0; begin < count; begin += GridPickBatch::kMax) {
        const int n = int(std::min<size_t>(GridPickBatch::kMax, count - begin));
        // Whole vectors of every target: the padding repeats the last query.
        batch.count = (n + kPad - 1) / kPad * kPad;
        auto query = [&](int i) -> const PickQuery& {
            return queries[begin + size_t(std::min(i, n - 1))];
        };
        for (int i = 0; i < batch.count; ++i) {
            const PickQuery& q = query(i);
            Vec3 centre;
            batch.list[i] = int32_t(cellOf(q.p, &centre) * 6 + size_t(normalBin(q.n)));
            const Vec3 origin = centre - q.p;  // as laneWeights forms it
            batch.ox[i] = origin.x, batch.oy[i] = origin.y, batch.oz[i] = origin.z;
        }
        // The lists requested in a loop of their own (see PathExtender::snapBatch), while
        // the rest of the arguments are laid out.
        for (int i = 0; i < n; ++i) __builtin_prefetch(&m_lists[size_t(batch.list[i])]);
        for (int i = 0; i < batch.count; ++i) {
            const PickQuery& q = query(i);
            batch.nx[i] = q.n.x, batch.ny[i] = q.n.y, batch.nz[i] = q.n.z;
            batch.dx[i] = q.dir.x, batch.dy[i] = q.dir.y, batch.dz[i] = q.dir.z;
            batch.u[i] = q.u;
        }
        pickLanes(m_lists.data(), batch, m_cell / kOffsetSteps, m_invScale, behindSlope, chosen);
        for (int i = 0; i < n; ++i) {
            const CandidateList& list = m_lists[size_t(batch.list[i])];
            const int c = chosen[i];
            slot[begin + size_t(i)] = c < 0 ? kInvalidId : list.slot[c];
            serial[begin + size_t(i)] = c < 0 ? 0 : list.serial[c];
        }
    }
}

}  // namespace viscache
