#include "viscache/scene/dielectric_bxdf.h"

#include "viscache/scene/fresnel.h"
#include "viscache/scene/shading_frame.h"

namespace viscache {

float DielectricBxdf::reflectProbability(float f) const {
    float r = f * m_kr.average(), t = (1 - f) * m_kt.average();
    return r + t > 0 ? r / (r + t) : 0;
}

bool DielectricBxdf::halfVector(Vec3 wo, Vec3 wi, Vec3& wm, float& etap) const {
    float cosO = wo.z, cosI = wi.z;
    if (cosO == 0 || cosI == 0) return false;
    bool reflect = cosO * cosI > 0;
    etap = reflect ? 1 : (cosO > 0 ? m_eta : 1 / m_eta);
    wm = wi * etap + wo;
    if (lengthSquared(wm) == 0) return false;
    wm = faceForward(normalize(wm), Vec3(0, 0, 1));
    // Both directions must see the front of the microfacet from their own side.
    return dot(wm, wi) * cosI > 0 && dot(wm, wo) * cosO > 0;
}

Color DielectricBxdf::eval(Vec3 wo, Vec3 wi) const {
    Vec3 wm;
    float etap;
    if (m_smooth || !halfVector(wo, wi, wm, etap)) return {};
    float f = frDielectric(dot(wo, wm), m_eta);
    float dg = m_distribution.d(wm) * m_distribution.g(wo, wi);
    if (etap == 1) return m_kr * (dg * f / std::abs(4 * wo.z * wi.z));
    float denom = sqr(dot(wi, wm) + dot(wo, wm) / etap) * wo.z * wi.z;
    float ft = dg * (1 - f) * std::abs(dot(wi, wm) * dot(wo, wm) / denom);
    return m_kt * (ft / (etap * etap));
}

float DielectricBxdf::pdf(Vec3 wo, Vec3 wi) const {
    Vec3 wm;
    float etap;
    if (m_smooth || !halfVector(wo, wi, wm, etap)) return 0;
    float pr = reflectProbability(frDielectric(dot(wo, wm), m_eta));
    // visibleD mirrors wo seen from inside to the upper side, as sampleVisible does.
    float dVis = m_distribution.visibleD(wo, wm);
    if (etap == 1) return dVis / (4 * std::abs(dot(wo, wm))) * pr;
    float denom = sqr(dot(wi, wm) + dot(wo, wm) / etap);
    return dVis * std::abs(dot(wi, wm)) / denom * (1 - pr);
}

std::optional<BsdfSample> DielectricBxdf::sampleSmooth(Vec3 wo, float uc) const {
    float f = frDielectric(wo.z, m_eta);
    float pr = reflectProbability(f);
    BsdfSample s;
    s.specular = true;
    if (uc < pr) {
        s.wi = Vec3(-wo.x, -wo.y, wo.z);
        s.f = m_kr * (f / absCosTheta(s.wi));
        s.pdf = pr;
        return s;
    }
    std::optional<Refraction> r = refract(wo, Vec3(0, 0, 1), m_eta);
    if (!r || r->wt.z == 0 || pr >= 1) return std::nullopt;
    s.wi = r->wt;
    s.f = m_kt * ((1 - f) / (absCosTheta(s.wi) * r->etap * r->etap));
    s.pdf = 1 - pr;
    s.eta = r->etap;
    return s;
}

std::optional<BsdfSample> DielectricBxdf::sample(Vec3 wo, float uc, Vec2 u) const {
    if (wo.z == 0) return std::nullopt;
    if (m_smooth) return sampleSmooth(wo, uc);
    // wm faces +z; seen from below, wo meets the facet from its back, where frDielectric and
    // refract take their inside (cos < 0) branch.
    Vec3 wm = m_distribution.sampleVisible(wo, u);
    float f = frDielectric(dot(wo, wm), m_eta);
    BsdfSample s;
    if (uc < reflectProbability(f)) {
        s.wi = reflect(wo, wm);
        if (!sameHemisphere(wo, s.wi)) return std::nullopt;
        return s;
    }
    std::optional<Refraction> r = refract(wo, wm, m_eta);
    if (!r || sameHemisphere(wo, r->wt) || r->wt.z == 0) return std::nullopt;
    s.wi = r->wt;
    s.eta = r->etap;
    return s;
}

}  // namespace viscache
