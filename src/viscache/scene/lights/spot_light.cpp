#include "viscache/scene/lights/spot_light.h"

#include "viscache/scene/lights/light_common.h"

namespace viscache {

namespace {
float cosDegrees(float deg) { return std::cos(deg * (kPi / 180.0f)); }
}  // namespace

SpotLight::SpotLight(const Transform& spotToWorld, Color intensity, float coneAngleDeg,
                     float coneDeltaDeg)
    : m_worldToSpot(spotToWorld.inverse()),
      m_position(spotToWorld.applyPoint(Vec3(0, 0, 0))),
      m_intensity(intensity),
      m_cosTotalWidth(cosDegrees(coneAngleDeg)),
      m_cosFalloffStart(cosDegrees(coneAngleDeg - coneDeltaDeg)) {}

float SpotLight::falloff(Vec3 w) const {
    Vec3 wl = normalize(m_worldToSpot.applyVector(w));
    float cosTheta = wl.z;
    if (cosTheta < m_cosTotalWidth) return 0.0f;
    if (cosTheta >= m_cosFalloffStart) return 1.0f;
    float delta = (cosTheta - m_cosTotalWidth) / (m_cosFalloffStart - m_cosTotalWidth);
    return (delta * delta) * (delta * delta);
}

std::optional<LightSample> SpotLight::sampleLi(Vec3 p, Vec2) const {
    std::optional<LightSample> s = detail::sampleTowards(p, m_position);
    if (!s) return std::nullopt;
    s->Li = m_intensity * (falloff(-s->wi) / (s->distance * s->distance));
    s->pdf = 1.0f;
    s->delta = true;
    return s;
}

std::optional<EmissionSample> SpotLight::sampleLe(Vec2, Vec2 uDir) const {
    EmissionSample e;
    e.origin = m_position;
    e.dir =
        normalize(m_worldToSpot.inverse().applyVector(sampleUniformCone(uDir, m_cosTotalWidth)));
    e.pdfPos = 1.0f;  // a delta in position
    e.pdfDir = uniformConePdf(m_cosTotalWidth);
    e.weight = m_intensity * (falloff(e.dir) / e.pdfDir);
    if (!(e.pdfDir > 0.0f) || e.weight.isBlack()) return std::nullopt;
    return e;
}

float SpotLight::power() const {
    return m_intensity.luminance() * 2.0f * kPi *
           (1.0f - 0.5f * (m_cosFalloffStart + m_cosTotalWidth));
}

}  // namespace viscache
