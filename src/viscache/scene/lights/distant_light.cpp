#include "viscache/scene/lights/distant_light.h"

#include "viscache/scene/lights/light_common.h"

namespace viscache {

void DistantLight::preprocess(Vec3 sceneMin, Vec3 sceneMax) {
    m_sceneRadius = detail::boundingSphereRadius(sceneMin, sceneMax);
    m_sceneCentre = (sceneMin + sceneMax) * 0.5f;
}

std::optional<EmissionSample> DistantLight::sampleLe(Vec2 uPos, Vec2) const {
    if (!(m_sceneRadius > 0)) return std::nullopt;
    EmissionSample s;
    s.dir = -m_wLight;
    s.origin = detail::originOnSceneDisc(m_sceneCentre, m_sceneRadius, s.dir, uPos);
    s.pdfPos = 1.0f / (kPi * sqr(m_sceneRadius));
    s.pdfDir = 1.0f;
    s.weight = m_L / s.pdfPos;
    return s;
}

std::optional<LightSample> DistantLight::sampleLi(Vec3, Vec2) const {
    LightSample s;
    s.wi = m_wLight;
    s.distance = kInfinity;
    s.Li = m_L;
    s.pdf = 1.0f;
    s.delta = true;
    return s;
}

float DistantLight::power() const { return m_L.luminance() * kPi * sqr(m_sceneRadius); }

}  // namespace viscache
