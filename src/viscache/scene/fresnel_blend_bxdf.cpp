#include "viscache/scene/fresnel_blend_bxdf.h"

#include "viscache/scene/fresnel.h"
#include "viscache/scene/shading_frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

Color FresnelBlendBxdf::eval(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return {};
    return withUpperWo(wo, wi, [&](Vec3 o, Vec3 i) {
        // Ashikhmin-Shirley's diffuse term: energy the coat does not reflect, with their
        // normalisation 28 / (23 pi).
        float fade = (1 - schlickWeight(0.5f * i.z)) * (1 - schlickWeight(0.5f * o.z));
        Color diffuse = m_rd * (Color(1) - m_rs) * (28.0f / (23.0f * kPi) * fade);
        Vec3 wm = o + i;
        if (lengthSquared(wm) == 0) return diffuse;
        wm = normalize(wm);
        float cosIm = dot(i, wm);
        Color schlick = m_rs + (Color(1) - m_rs) * schlickWeight(cosIm);
        Color specular =
            schlick * (m_distribution.d(wm) / (4 * std::abs(cosIm) * std::max(i.z, o.z)));
        return diffuse + specular;
    });
}

void FresnelBlendBxdf::packLane(LobeLanes& lanes, int lane) const {
    storeLane(lanes.r, m_rd, lane);
    storeLane(lanes.s, m_rs, lane);
    lanes.alphaX[lane] = m_distribution.alphaX();
    lanes.alphaY[lane] = m_distribution.alphaY();
}

float FresnelBlendBxdf::pdf(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return 0;
    return withUpperWo(wo, wi, [&](Vec3 o, Vec3 i) {
        float p = cosineHemispherePdf(i.z);
        Vec3 wm = o + i;
        if (lengthSquared(wm) > 0) {
            wm = normalize(wm);
            float cosOm = dot(o, wm);
            if (cosOm > 0) p += m_distribution.visibleD(o, wm) / (4 * cosOm);
        }
        return 0.5f * p;
    });
}

std::optional<BsdfSample> FresnelBlendBxdf::sample(Vec3 wo, float uc, Vec2 u) const {
    return sampleWithUpperWo(wo, [&](Vec3 o) -> std::optional<Vec3> {
        if (uc < 0.5f) return sampleCosineHemisphere(u);
        Vec3 wi = reflect(o, m_distribution.sampleVisible(o, u));
        if (wi.z <= 0) return std::nullopt;
        return wi;
    });
}

}  // namespace viscache
