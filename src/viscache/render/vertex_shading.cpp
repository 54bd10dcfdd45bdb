#include "viscache/render/vertex_shading.h"

#include <algorithm>

namespace viscache {

void VertexShading::packLane(MixLanes& lanes, int lane, Vec3 wiLocal) const {
    m_mix.packLane(lanes, lane);
    for (int c = 0; c < 3; ++c) {
        lanes.wo[c][lane] = m_wo[c];
        lanes.wi[c][lane] = wiLocal[c];
    }
}

void ShadingValues::add(const VertexShading& shading, Vec3 wiLocal, Color* f, float* pdf) {
    const uint32_t signature = shading.laneSignature();
    if (signature == 0) {
        *f = shading.eval(wiLocal);
        if (pdf) *pdf = shading.pdf(wiLocal);
        return;
    }
    // A round meets a handful of signatures (one per kind of material): a linear search.
    size_t g = 0;
    while (g < m_used && m_groups[g].signature != signature) ++g;
    if (g == m_used) {
        if (m_used == m_groups.size()) m_groups.emplace_back();
        m_groups[m_used].signature = signature;
        m_groups[m_used++].requests.clear();
    }
    m_groups[g].requests.push_back({&shading, wiLocal, f, pdf});
}

void ShadingValues::run() {
    for (size_t g = 0; g < m_used; ++g) runGroup(m_groups[g]);
    m_used = 0;
}

void ShadingValues::runGroup(const Group& group) {
    alignas(64) float f[3][kMixLanes], pdf[kMixLanes];
    m_lanes.signature = group.signature;
    const size_t n = group.requests.size();
    for (size_t start = 0; start < n; start += kMixLanes) {
        const int count = int(std::min<size_t>(kMixLanes, n - start));
        for (int lane = 0; lane < count; ++lane) {
            const Request& r = group.requests[start + size_t(lane)];
            r.shading->packLane(m_lanes, lane, r.wi);
        }
        evalMixLanes(m_lanes, f[0], f[1], f[2], pdf);
        for (int lane = 0; lane < count; ++lane) {
            const Request& r = group.requests[start + size_t(lane)];
            *r.f = Color(f[0][lane], f[1][lane], f[2][lane]);
            if (r.pdf) *r.pdf = pdf[lane];
        }
    }
}

void SampledDirections::add(LaneDirection kind, Vec3 wo, Vec2 u, float alphaX, float alphaY,
                            Vec3* wi, bool* drawn) {
    (kind == LaneDirection::kCosine ? m_cosine : m_visible)
        .push_back({wo, u, alphaX, alphaY, wi, drawn});
}

void SampledDirections::run() {
    runKind(LaneDirection::kCosine, m_cosine);
    runKind(LaneDirection::kVisible, m_visible);
    m_cosine.clear();
    m_visible.clear();
}

void SampledDirections::runKind(LaneDirection kind, const std::vector<Request>& requests) {
    alignas(64) float wi[3][kMixLanes], valid[kMixLanes];
    const size_t n = requests.size();
    for (size_t start = 0; start < n; start += kMixLanes) {
        const int count = int(std::min<size_t>(kMixLanes, n - start));
        for (int lane = 0; lane < count; ++lane) {
            const Request& r = requests[start + size_t(lane)];
            m_lanes.u[0][lane] = r.u.x;
            m_lanes.u[1][lane] = r.u.y;
            for (int c = 0; c < 3; ++c) m_lanes.wo[c][lane] = r.wo[c];
            m_lanes.alphaX[lane] = r.alphaX;
            m_lanes.alphaY[lane] = r.alphaY;
        }
        sampleDirectionLanes(kind, m_lanes, wi[0], wi[1], wi[2], valid);
        for (int lane = 0; lane < count; ++lane) {
            const Request& r = requests[start + size_t(lane)];
            *r.wi = Vec3(wi[0][lane], wi[1][lane], wi[2][lane]);
            *r.drawn = valid[lane] > 0;
        }
    }
}

}  // namespace viscache
