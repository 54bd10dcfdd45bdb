#include "viscache/scene/lights/point_light.h"

#include "viscache/scene/lights/light_common.h"

namespace viscache {

std::optional<LightSample> PointLight::sampleLi(Vec3 p, Vec2) const {
    std::optional<LightSample> s = detail::sampleTowards(p, m_position);
    if (!s) return std::nullopt;
    s->Li = m_intensity / (s->distance * s->distance);
    s->pdf = 1.0f;
    s->delta = true;
    return s;
}

std::optional<EmissionSample> PointLight::sampleLe(Vec2, Vec2 uDir) const {
    EmissionSample e;
    e.origin = m_position;
    e.dir = sampleUniformSphere(uDir);
    e.pdfPos = 1.0f;  // a delta in position
    e.pdfDir = uniformSpherePdf();
    e.weight = m_intensity / e.pdfDir;
    return e;
}

float PointLight::power() const { return 4.0f * kPi * m_intensity.luminance(); }

}  // namespace viscache
