#include "viscache/scene/microfacet.h"

namespace viscache {

TrowbridgeReitz::TrowbridgeReitz(float alphaX, float alphaY)
    : m_alphaX(std::max(alphaX, kMinAlpha)), m_alphaY(std::max(alphaY, kMinAlpha)) {}

float TrowbridgeReitz::roughnessToAlpha(float roughness) {
    roughness = std::max(roughness, 1e-3f);
    float x = std::log(roughness);
    return 1.62142f + 0.819955f * x + 0.1734f * x * x + 0.0171201f * x * x * x +
           0.000640711f * x * x * x * x;
}

float TrowbridgeReitz::d(Vec3 wm) const {
    if (wm.z <= 0) return 0;
    // 1 / (pi ax ay (x^2/ax^2 + y^2/ay^2 + z^2)^2) for a unit wm: the tan^2/cos^4 form without
    // its division by cos^4, so it stays finite at grazing normals.
    float sx = wm.x / m_alphaX, sy = wm.y / m_alphaY;
    float e = sx * sx + sy * sy + wm.z * wm.z;
    return 1 / (kPi * m_alphaX * m_alphaY * e * e);
}

float TrowbridgeReitz::lambda(Vec3 w) const {
    float z2 = w.z * w.z;
    if (z2 == 0) return kInfinity;
    float a2Tan2 = (sqr(m_alphaX * w.x) + sqr(m_alphaY * w.y)) / z2;
    return (std::sqrt(1 + a2Tan2) - 1) / 2;
}

float TrowbridgeReitz::visibleD(Vec3 w, Vec3 wm) const {
    if (w.z < 0) w = -w;
    if (w.z == 0) return 0;
    return g1(w) / w.z * d(wm) * std::max(0.0f, dot(w, wm));
}

Vec3 TrowbridgeReitz::sampleVisible(Vec3 w, Vec2 u) const {
    if (w.z < 0) w = -w;
    // Stretch the view direction to the configuration where the distribution is the unit
    // hemisphere, sample the projected hemisphere there, and unstretch (Heitz 2018, listing 1).
    Vec3 vh = normalize(Vec3(m_alphaX * w.x, m_alphaY * w.y, w.z));
    float lenSq = vh.x * vh.x + vh.y * vh.y;
    Vec3 t1 = lenSq > 0 ? Vec3(-vh.y, vh.x, 0) / std::sqrt(lenSq) : Vec3(1, 0, 0);
    Vec3 t2 = cross(vh, t1);
    float r = std::sqrt(u.x);
    float phi = 2 * kPi * u.y;
    float p1 = r * std::cos(phi);
    float p2 = r * std::sin(phi);
    float s = 0.5f * (1 + vh.z);
    p2 = (1 - s) * safeSqrt(1 - p1 * p1) + s * p2;
    Vec3 nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1 - p1 * p1 - p2 * p2);
    return normalize(Vec3(m_alphaX * nh.x, m_alphaY * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace viscache
