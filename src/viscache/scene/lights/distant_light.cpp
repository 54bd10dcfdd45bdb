#include "viscache/scene/lights/distant_light.h"

#include "viscache/scene/lights/light_common.h"

namespace viscache {

void DistantLight::preprocess(Vec3 sceneMin, Vec3 sceneMax) {
    m_sceneRadius = detail::boundingSphereRadius(sceneMin, sceneMax);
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
