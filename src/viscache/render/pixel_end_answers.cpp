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
    for (int i = 0; i < padded; ++i) {
        const uint32_t slot = m_pixelSlot[size_t(i)];
        record[size_t(i)] =
            int32_t(slot == kInvalidId ? slots.size()
                                       : size_t(std::lower_bound(slots.begin(), slots.end(), slot) -
                                                slots.begin()));
    }
    const int n = unseen.count();
    m_bySlot.resize(slots.size() * size_t(n));
    for (size_t s = 0; s < slots.size(); ++s) {
        const Record& r = cache.record(slots[s]);
        const DistanceMap map = cache.distanceMap(slots[s]);
        for (int b = 0; b < n; b += kMaxBatch) {
            const size_t o = size_t(b);
            const TargetBatch targets{&unseen.x[o],  &unseen.y[o],  &unseen.z[o],
                                      &unseen.nx[o], &unseen.ny[o], &unseen.nz[o],
                                      std::min(kMaxBatch, n - b)};
            mapSeesBatch(cache.layout(), map, r.p, r.frame, targets, &m_bySlot[s * size_t(n) + o]);
        }
    }
    credit.assign(slots.size() + 1, 0.0f);
    // Per VPL, so that the gathers of one VPL's answers read one short row.
    const size_t row = slots.size() + 1;
    answers.resize(row * size_t(n));
    for (int u = 0; u < n; ++u) {
        float* out = &answers[size_t(u) * row];
        for (size_t s = 0; s < slots.size(); ++s) out[s] = m_bySlot[s * size_t(n) + size_t(u)];
        out[slots.size()] = -1.0f;
    }
}

void PixelEndAnswers::creditUtility(VisibilityCache& cache) const {
    for (size_t s = 0; s < slots.size(); ++s)
        if (credit[s] > 0.0f) cache.addUtility(slots[s], credit[s]);
}

}  // namespace viscache
