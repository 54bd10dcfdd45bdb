#include "viscache/scene/specular_bxdf.h"

#include "viscache/scene/shading_frame.h"

namespace viscache {

std::optional<BsdfSample> SpecularReflectionBxdf::sample(Vec3 wo, float, Vec2) const {
    if (wo.z == 0) return std::nullopt;
    BsdfSample s;
    s.wi = Vec3(-wo.x, -wo.y, wo.z);
    s.f = m_r * m_fresnel.eval(s.wi.z) / absCosTheta(s.wi);
    s.pdf = 1;
    s.specular = true;
    return s;
}

std::optional<BsdfSample> SpecularTransmissionBxdf::sample(Vec3 wo, float, Vec2) const {
    if (wo.z == 0) return std::nullopt;
    std::optional<Refraction> r = refract(wo, Vec3(0, 0, 1), m_eta);
    if (!r || r->wt.z == 0) return std::nullopt;  // total internal reflection: no transmission
    float fr = frDielectric(wo.z, m_eta);
    BsdfSample s;
    s.wi = r->wt;
    s.f = m_t * ((1 - fr) / (absCosTheta(s.wi) * r->etap * r->etap));
    s.pdf = 1;
    s.specular = true;
    s.eta = r->etap;
    return s;
}

std::optional<BsdfSample> PassThroughBxdf::sample(Vec3 wo, float, Vec2) const {
    if (wo.z == 0) return std::nullopt;
    BsdfSample s;
    s.wi = -wo;
    s.f = m_t / absCosTheta(s.wi);
    s.pdf = 1;
    s.specular = true;
    return s;
}

}  // namespace viscache
