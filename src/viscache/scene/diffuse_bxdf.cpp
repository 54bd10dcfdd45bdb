#include "viscache/scene/diffuse_bxdf.h"

#include "viscache/scene/shading_frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {
/// Cosine sample on wo's side of the surface.
std::optional<BsdfSample> sampleCosineOnWoSide(Vec3 wo, Vec2 u) {
    return sampleWithUpperWo(wo, [&](Vec3) { return std::optional(sampleCosineHemisphere(u)); });
}
}  // namespace

Color LambertBxdf::eval(Vec3 wo, Vec3 wi) const {
    return sameHemisphere(wo, wi) ? m_r * kInvPi : Color();
}

void LambertBxdf::packLane(LobeLanes& lanes, int lane) const { storeLane(lanes.r, m_r, lane); }

float LambertBxdf::pdf(Vec3 wo, Vec3 wi) const {
    return sameHemisphere(wo, wi) ? cosineHemispherePdf(absCosTheta(wi)) : 0;
}

std::optional<BsdfSample> LambertBxdf::sample(Vec3 wo, float, Vec2 u) const {
    return sampleCosineOnWoSide(wo, u);
}

OrenNayarBxdf::OrenNayarBxdf(Color r, float sigmaDegrees) : m_r(r) {
    float sigma = sigmaDegrees * kPi / 180;
    float s2 = sigma * sigma;
    m_a = 1 - s2 / (2 * (s2 + 0.33f));
    m_b = 0.45f * s2 / (s2 + 0.09f);
}

Color OrenNayarBxdf::eval(Vec3 wo, Vec3 wi) const {
    if (!sameHemisphere(wo, wi)) return {};
    float cosI = std::abs(wi.z), cosO = std::abs(wo.z);
    float sinI = safeSqrt(1 - cosI * cosI), sinO = safeSqrt(1 - cosO * cosO);
    // cos(phi_i - phi_o) from the tangent-plane components, guarded at the pole.
    float maxCos = 0;
    if (sinI > 1e-4f && sinO > 1e-4f) {
        float cosPhiI = wi.x / sinI, sinPhiI = wi.y / sinI;
        float cosPhiO = wo.x / sinO, sinPhiO = wo.y / sinO;
        maxCos = std::max(0.0f, cosPhiI * cosPhiO + sinPhiI * sinPhiO);
    }
    float sinAlpha, tanBeta;
    if (cosI > cosO) {
        sinAlpha = sinO;
        tanBeta = sinI / cosI;
    } else {
        sinAlpha = sinI;
        tanBeta = cosO > 0 ? sinO / cosO : 0;
    }
    return m_r * (kInvPi * (m_a + m_b * maxCos * sinAlpha * tanBeta));
}

void OrenNayarBxdf::packLane(LobeLanes& lanes, int lane) const {
    storeLane(lanes.r, m_r, lane);
    lanes.a[lane] = m_a;
    lanes.b[lane] = m_b;
}

float OrenNayarBxdf::pdf(Vec3 wo, Vec3 wi) const {
    return sameHemisphere(wo, wi) ? cosineHemispherePdf(absCosTheta(wi)) : 0;
}

std::optional<BsdfSample> OrenNayarBxdf::sample(Vec3 wo, float, Vec2 u) const {
    return sampleCosineOnWoSide(wo, u);
}

}  // namespace viscache
