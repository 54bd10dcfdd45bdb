#include "viscache/scene/lights/infinite_light.h"

#include "viscache/scene/lights/light_common.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {
/// Light-space -> world and back for directions; renormalised because scene transforms may
/// carry a uniform scale.
Vec3 transformDirection(const Transform& t, Vec3 v) { return normalize(t.applyVector(v)); }
}  // namespace

InfiniteLight::InfiniteLight(const Transform& lightToWorld, Color L)
    : m_lightToWorld(lightToWorld), m_worldToLight(lightToWorld.inverse()), m_L(L) {
    m_averageLuminance = std::max(0.0f, L.luminance());
}

InfiniteLight::InfiniteLight(const Transform& lightToWorld, Image map, Color scale)
    : m_lightToWorld(lightToWorld), m_worldToLight(lightToWorld.inverse()), m_L(scale),
      m_map(std::move(map)) {
    if (m_map.width <= 0 || m_map.height <= 0 ||
        m_map.pixels.size() != size_t(m_map.width) * size_t(m_map.height)) {
        m_map = Image();  // an empty map would divide by zero below; treat it as constant
        m_averageLuminance = std::max(0.0f, m_L.luminance());
        return;
    }
    for (Color& c : m_map.pixels) c = c * scale;
    buildDistribution();
}

void InfiniteLight::buildDistribution() {
    const int w = m_map.width, h = m_map.height;
    std::vector<float> lum(size_t(w) * h);
    for (size_t i = 0; i < lum.size(); ++i) {
        float l = m_map.pixels[i].luminance();
        lum[i] = std::isfinite(l) ? std::max(0.0f, l) : 0.0f;
    }
    // The integral of the bilinear reconstruction over a pixel is the (1/8, 3/4, 1/8) filter of
    // the pixels around it (per axis); weighting by it keeps pdf > 0 wherever Le > 0.
    auto at = [&](int x, int y) {
        x = (x % w + w) % w;
        y = clamp(y, 0, h - 1);
        return lum[size_t(y) * w + x];
    };
    std::vector<float> rows(lum.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            rows[size_t(y) * w + x] = 0.125f * at(x - 1, y) + 0.75f * at(x, y) + 0.125f * at(x + 1, y);
    std::vector<float> weights(lum.size());
    for (int y = 0; y < h; ++y) {
        // The mean of sin(theta) over the row rather than its centre value: the row's exact
        // solid angle, so the integral (and power()) of a constant map is exact at any size.
        float theta0 = kPi * float(y) / float(h), theta1 = kPi * float(y + 1) / float(h);
        float sinTheta = (std::cos(theta0) - std::cos(theta1)) / (theta1 - theta0);
        for (int x = 0; x < w; ++x) {
            auto r = [&](int yy) { return rows[size_t(clamp(yy, 0, h - 1)) * w + x]; };
            float f = 0.125f * r(y - 1) + 0.75f * r(y) + 0.125f * r(y + 1);
            weights[size_t(y) * w + x] = f * sinTheta;
        }
    }
    m_distribution = std::make_unique<Distribution2D>(weights.data(), size_t(w), size_t(h));
    // integral() = mean over the unit square of lum * sin(theta); d(omega) = 2 pi^2 sin du dv,
    // so the solid-angle integral is 2 pi^2 * integral and the average divides by 4 pi.
    m_averageLuminance = 0.5f * kPi * m_distribution->integral();
}

void InfiniteLight::preprocess(Vec3 sceneMin, Vec3 sceneMax) {
    m_sceneRadius = detail::boundingSphereRadius(sceneMin, sceneMax);
    m_sceneCentre = (sceneMin + sceneMax) * 0.5f;
}

std::optional<EmissionSample> InfiniteLight::sampleLe(Vec2 uPos, Vec2 uDir) const {
    if (!(m_sceneRadius > 0)) return std::nullopt;
    std::optional<LightSample> ls = sampleLi(Vec3(), uDir);
    if (!ls || !(ls->pdf > 0)) return std::nullopt;
    EmissionSample s;
    s.dir = -ls->wi;
    s.origin = detail::originOnSceneDisc(m_sceneCentre, m_sceneRadius, s.dir, uPos);
    s.pdfPos = 1.0f / (kPi * sqr(m_sceneRadius));
    s.pdfDir = ls->pdf;
    s.weight = ls->Li / (s.pdfPos * s.pdfDir);
    return s;
}

Vec2 InfiniteLight::directionToUv(Vec3 w) {
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2.0f * kPi;
    float theta = std::acos(clamp(w.z, -1.0f, 1.0f));
    return {std::min(phi * kInv2Pi, kOneMinusEpsilon), std::min(theta * kInvPi, kOneMinusEpsilon)};
}

Vec3 InfiniteLight::uvToDirection(Vec2 st) {
    float phi = st.x * 2.0f * kPi, theta = st.y * kPi;
    float sinTheta = std::sin(theta);
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), std::cos(theta)};
}

Color InfiniteLight::lookup(Vec2 st) const {
    if (!hasMap()) return m_L;
    const int w = m_map.width, h = m_map.height;
    float x = st.x * float(w) - 0.5f, y = st.y * float(h) - 0.5f;
    float fx0 = std::floor(x), fy0 = std::floor(y);
    float dx = x - fx0, dy = y - fy0;
    int x0 = int(fx0), y0 = int(fy0);
    auto px = [&](int xi, int yi) {
        xi = (xi % w + w) % w;  // phi wraps around
        yi = clamp(yi, 0, h - 1);  // theta does not: the poles are edges of the image
        return m_map.at(xi, yi);
    };
    return px(x0, y0) * ((1 - dx) * (1 - dy)) + px(x0 + 1, y0) * (dx * (1 - dy)) +
           px(x0, y0 + 1) * ((1 - dx) * dy) + px(x0 + 1, y0 + 1) * (dx * dy);
}

Color InfiniteLight::Le(Vec3 dir) const {
    if (!hasMap()) return m_L;
    return lookup(directionToUv(transformDirection(m_worldToLight, dir)));
}

std::optional<LightSample> InfiniteLight::sampleLi(Vec3, Vec2 u) const {
    LightSample s;
    s.distance = kInfinity;
    s.delta = false;
    if (!hasMap()) {
        s.wi = transformDirection(m_lightToWorld, sampleUniformSphere(u));
        s.pdf = uniformSpherePdf();
        s.Li = m_L;
        return s;
    }
    float pdfUv = 0;
    Vec2 st = m_distribution->sampleContinuous(u, &pdfUv);
    if (!(pdfUv > 0)) return std::nullopt;
    float sinTheta = std::sin(st.y * kPi);
    if (!(sinTheta > 0)) return std::nullopt;  // the pole: a zero-area set of directions
    s.wi = transformDirection(m_lightToWorld, uvToDirection(st));
    s.pdf = pdfUv / (2.0f * kPi * kPi * sinTheta);
    s.Li = lookup(st);
    return s;
}

float InfiniteLight::pdfLi(Vec3, Vec3 wi, Vec3, Vec3) const {
    if (!hasMap()) return uniformSpherePdf();
    Vec3 wl = transformDirection(m_worldToLight, wi);
    float sinTheta = safeSqrt(1.0f - wl.z * wl.z);
    if (!(sinTheta > 0)) return 0.0f;
    return m_distribution->pdf(directionToUv(wl)) / (2.0f * kPi * kPi * sinTheta);
}

float InfiniteLight::power() const { return kPi * sqr(m_sceneRadius) * m_averageLuminance; }

}  // namespace viscache
