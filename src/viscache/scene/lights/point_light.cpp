#include "viscache/scene/lights/point_light.h"

namespace viscache {

std::optional<LightSample> PointLight::sampleLi(Vec3 p, Vec2) const {
    Vec3 d = m_position - p;
    float dist2 = lengthSquared(d);
    if (!(dist2 > 0)) return std::nullopt;  // receiver at the light: the 1/r^2 is infinite
    float dist = std::sqrt(dist2);
    LightSample s;
    s.wi = d / dist;
    s.distance = dist;
    s.Li = m_intensity / dist2;
    s.pdf = 1.0f;
    s.delta = true;
    return s;
}

float PointLight::power() const { return 4.0f * kPi * m_intensity.luminance(); }

}  // namespace viscache
