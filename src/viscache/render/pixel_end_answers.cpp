#include "viscache/render/pixel_end_answers.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace viscache {

void UnseenVpls::find(const VisibilityCache& cache, const std::vector<Vpl>& vpls,
                      const std::vector<AssignedRecords>& records) {
    // Whether each is seen, in parallel (three lookups a VPL), then the unseen in order.
    std::vector<uint8_t> seen(vpls.size());
    tbb::parallel_for(size_t(0), vpls.size(), [&](size_t i) {
        bool any = false;  // a VPL without records is unseen: the pixels' may capture it
        for (int r = 0; r < records[i].count && !any; ++r)
            any = recordSees(cache, records[i].slot[r], vpls[i].p, vpls[i].ng) >= 0.5f;
        seen[i] = any;
    });
    for (auto* v : {&x, &y, &z, &nx, &ny, &nz}) v->clear();
    index.assign(vpls.size(), -1);
    for (size_t i = 0; i < vpls.size(); ++i)
        if (!seen[i]) add(i, vpls[i].p, vpls[i].ng);
}

void PixelEndAnswers::compute(const VisibilityCache& cache, const RecordGrid& grid,
                              const UnseenVpls& unseen, const float* px, const float* py,
                              const float* pz, const float* gx, const float* gy, const float* gz,
                              int count, int padded) {
    assignPixels(cache, grid, px, py, pz, gx, gy, gz, count, padded);
    answered.assign(size_t(padded), 0.0f);
    answers.assign((slots.size() + 1) * size_t(unseen.count()), -1.0f);
    for (size_t s = 0; s < slots.size(); ++s) answerSlot(cache, unseen, s);
}

void PixelEndAnswers::assignPixels(const VisibilityCache& cache, const RecordGrid& grid,
                                   const float* px, const float* py, const float* pz,
                                   const float* gx, const float* gy, const float* gz, int count,
                                   int padded) {
    m_pixelSlot.assign(size_t(padded), kInvalidId);
    slots.clear();
    for (int i = 0; i < count; ++i) {
        const AssignedRecords a =
            assignRecords(cache, &grid, Vec3(px[i], py[i], pz[i]), Vec3(gx[i], gy[i], gz[i]));
        if (a.count == 0) continue;
        m_pixelSlot[size_t(i)] = a.slot[0];
        slots.push_back(a.slot[0]);
    }
    std::sort(slots.begin(), slots.end());
    slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
    record.resize(size_t(padded));
    m_reach.assign(slots.size(), 0.0f);
    for (int i = 0; i < padded; ++i) {
        const uint32_t slot = m_pixelSlot[size_t(i)];
        if (slot == kInvalidId) {
            record[size_t(i)] = int32_t(slots.size());
            continue;
        }
        const size_t s = size_t(std::lower_bound(slots.begin(), slots.end(), slot) - slots.begin());
        record[size_t(i)] = int32_t(s);
        m_reach[s] = std::max(m_reach[s], length(Vec3(px[i], py[i], pz[i]) - cache.record(slot).p));
    }
}

void PixelEndAnswers::answerSlot(const VisibilityCache& cache, const UnseenVpls& unseen, size_t s) {
    const Record& r = cache.record(slots[s]);
    const float reach = m_reach[s];
    m_asked.clear();
    for (int u = 0; u < unseen.count(); ++u) {
        const Vec3 o(unseen.x[u] - r.p.x, unseen.y[u] - r.p.y, unseen.z[u] - r.p.z);
        const float dist = length(o);
        // Clearly behind the record's plane: mapSeesBatch would answer -1 (its lz < 0).
        if (dot(o, r.frame.n) < -1e-3f * dist) continue;
        // Every pixel of the record lies behind the VPL's surface, by more than rounding:
        // ng . (pixel - VPL) <= ng . (record - VPL) + reach, so G is 0 for all of them.
        if (reach - (unseen.nx[u] * o.x + unseen.ny[u] * o.y + unseen.nz[u] * o.z) < -1e-4f * dist)
            continue;
        m_asked.push_back(u);
    }
    const size_t n = m_asked.size();
    for (auto* v : {&m_x, &m_y, &m_z, &m_nx, &m_ny, &m_nz, &m_out}) v->resize(n);
    for (size_t k = 0; k < n; ++k) {
        const size_t u = size_t(m_asked[k]);
        m_x[k] = unseen.x[u], m_y[k] = unseen.y[u], m_z[k] = unseen.z[u];
        m_nx[k] = unseen.nx[u], m_ny[k] = unseen.ny[u], m_nz[k] = unseen.nz[u];
    }
    const DistanceMap map = cache.distanceMap(slots[s]);
    for (size_t b = 0; b < n; b += size_t(kMaxBatch)) {
        const TargetBatch targets{&m_x[b],
                                  &m_y[b],
                                  &m_z[b],
                                  &m_nx[b],
                                  &m_ny[b],
                                  &m_nz[b],
                                  int(std::min(size_t(kMaxBatch), n - b))};
        mapSeesBatch(cache.layout(), map, r.p, r.frame, targets, &m_out[b]);
    }
    // Per VPL rows, so that the gathers of one VPL's answers read one short row.
    const size_t row = slots.size() + 1;
    for (size_t k = 0; k < n; ++k) answers[size_t(m_asked[k]) * row + s] = m_out[k];
}

void PixelEndAnswers::creditUtility(VisibilityCache& cache) {
    m_credit.assign(slots.size() + 1, 0.0f);
    for (size_t i = 0; i < answered.size(); ++i) m_credit[size_t(record[i])] += answered[i];
    for (size_t s = 0; s < slots.size(); ++s)
        if (m_credit[s] > 0.0f) cache.addUtility(slots[s], m_credit[s]);
}

}  // namespace viscache
