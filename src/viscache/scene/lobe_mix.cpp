#include "viscache/scene/lobe_mix.h"

#include <algorithm>

namespace viscache {

Color LobeMix::eval(Vec3 wo, Vec3 wi) const {
    if (rejects(wo, wi)) return {};
    Color f;
    for (int i = 0; i < m_count; ++i)
        if (!m_lobes[i]->isDelta()) f += m_lobes[i]->eval(wo, wi);
    return f;
}

void LobeMix::evalBatch(Vec3 wo, const DirectionBatch& wi, ColorBatch out) const {
    std::fill(out.r, out.r + wi.count, 0.0f);
    std::fill(out.g, out.g + wi.count, 0.0f);
    std::fill(out.b, out.b + wi.count, 0.0f);
    if (m_opaque && wo.z <= 0) return;
    for (int i = 0; i < m_count; ++i)
        if (!m_lobes[i]->isDelta()) m_lobes[i]->evalBatch(wo, wi, out);
    if (!m_opaque) return;
    for (int k = 0; k < wi.count; ++k)
        if (!(wi.z[k] > 0)) out.r[k] = out.g[k] = out.b[k] = 0.0f;
}

float LobeMix::pdf(Vec3 wo, Vec3 wi) const {
    if (rejects(wo, wi) || m_totalWeight <= 0) return 0;
    float p = 0;
    for (int i = 0; i < m_count; ++i)
        if (!m_lobes[i]->isDelta()) p += m_weights[i] * m_lobes[i]->pdf(wo, wi);
    return p / m_totalWeight;
}

std::optional<BsdfSample> LobeMix::sample(Vec3 wo, float uLobe, Vec2 u) const {
    bool needsValue = false;
    std::optional<BsdfSample> s = sampleDirection(wo, uLobe, u, &needsValue);
    if (!s || !needsValue) return s;
    return finishSample(*s, eval(wo, s->wi), pdf(wo, s->wi));
}

int LobeMix::chooseLobe(float uLobe, float* uc) const {
    // Choose lobe i by inverting the discrete CDF; the position of uLobe inside the chosen
    // interval is uniform again and drives the lobe's own discrete choice (glass R/T).
    float target = uLobe * m_totalWeight;
    int chosen = m_count - 1;
    float start = 0;
    for (int i = 0; i < m_count; ++i) {
        if (target < start + m_weights[i] || i == m_count - 1) {
            chosen = i;
            break;
        }
        start += m_weights[i];
    }
    *uc = std::max(std::min((target - start) / m_weights[chosen], kOneMinusEpsilon), 0.0f);
    return chosen;
}

uint32_t LobeMix::laneSignature() const {
    if (!m_opaque || m_count == 0) return 0;
    uint32_t signature = 1u << 31 | uint32_t(m_count);
    for (int i = 0; i < m_count; ++i) {
        const uint32_t kind = m_lobes[i]->laneKind();
        if (kind == uint32_t(LaneLobe::kNone)) return 0;
        signature |= kind << (3 + 5 * i);
    }
    return signature;
}

void LobeMix::packLane(MixLanes& lanes, int lane) const {
    lanes.totalWeight[lane] = m_totalWeight;
    for (int i = 0; i < m_count; ++i) {
        lanes.weight[i][lane] = m_weights[i];
        m_lobes[i]->packLane(lanes.lobes[i], lane);
    }
}

std::optional<BsdfSample> LobeMix::sampleDirection(Vec3 wo, float uLobe, Vec2 u,
                                                   bool* needsValue) const {
    *needsValue = false;
    if (m_count == 0 || (m_opaque && wo.z <= 0)) return std::nullopt;
    float uc = 0.0f;
    const int chosen = chooseLobe(uLobe, &uc);
    std::optional<BsdfSample> s = m_lobes[chosen]->sample(wo, uc, u);
    if (!s || rejects(wo, s->wi)) return std::nullopt;
    if (s->specular) {
        s->pdf *= m_weights[chosen] / m_totalWeight;
        if (!(s->pdf > 0) || !s->f.isFinite()) return std::nullopt;
        return s;
    }
    *needsValue = true;
    return s;
}

}  // namespace viscache
