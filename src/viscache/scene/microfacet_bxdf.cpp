#include "viscache/scene/microfacet_bxdf.h"

#include "viscache/scene/shading_frame.h"

namespace viscache {

Color MicrofacetReflectionBxdf::eval(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return {};
    return withUpperWo(wo, wi, [&](Vec3 o, Vec3 i) {
        Vec3 wm = o + i;
        if (lengthSquared(wm) == 0) return Color();
        wm = normalize(wm);
        Color f = m_fresnel.eval(dot(i, wm));
        return m_r * f * (m_distribution.d(wm) * m_distribution.g(o, i) / (4 * o.z * i.z));
    });
}

void MicrofacetReflectionBxdf::packLane(LobeLanes& lanes, int lane) const {
    storeLane(lanes.r, m_r, lane);
    lanes.alphaX[lane] = m_distribution.alphaX();
    lanes.alphaY[lane] = m_distribution.alphaY();
    lanes.eta[lane] = m_fresnel.eta;
    storeLane(lanes.s, m_fresnel.etaC, lane);
    storeLane(lanes.k, m_fresnel.k, lane);
}

float MicrofacetReflectionBxdf::pdf(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return 0;
    return withUpperWo(wo, wi, [&](Vec3 o, Vec3 i) {
        Vec3 wm = o + i;
        if (lengthSquared(wm) == 0) return 0.0f;
        wm = normalize(wm);
        float cosOm = dot(o, wm);
        if (cosOm <= 0) return 0.0f;
        // Jacobian of the reflection map wm -> wi: 1 / (4 |wo . wm|).
        return m_distribution.visibleD(o, wm) / (4 * cosOm);
    });
}

std::optional<BsdfSample> MicrofacetReflectionBxdf::sample(Vec3 wo, float, Vec2 u) const {
    return sampleWithUpperWo(wo, [&](Vec3 o) -> std::optional<Vec3> {
        Vec3 wi = reflect(o, m_distribution.sampleVisible(o, u));
        if (wi.z <= 0) return std::nullopt;
        return wi;
    });
}

}  // namespace viscache
