#pragma once
// Environment light at infinity (pbrt "infinite"): constant, or an equirectangular map.

#include <memory>

#include "viscache/scene/image.h"
#include "viscache/scene/light.h"
#include "viscache/util/distribution.h"
#include "viscache/util/transform.h"

namespace viscache {

/// Radiance arriving from every direction. With a map it follows pbrt-v3's equirectangular
/// parameterisation in light space: for a unit light-space direction w,
/// s = phi / 2pi with phi = atan2(w.y, w.x) in [0, 2pi), t = theta / pi with
/// theta = acos(w.z); pixel column s * width, row t * height, row 0 (the top of the image) at
/// theta = 0, i.e. light-space +z. Le is bilinear in the pixels (wrapping in s, clamped in t).
///
/// Sampling: a map is importance-sampled by a Distribution2D over its pixels weighted by
/// luminance * sin(theta) (sin averaged over the pixel's row), where each pixel's luminance is first filtered with the (1/8, 3/4,
/// 1/8) kernel in both axes: that is the exact integral of the bilinear Le over the pixel, so
/// every direction with Le > 0 has pdf > 0 (pbrt-v3's pixel-centred weights miss the
/// bilinear bleed into black neighbours, a bias). A constant light is sampled uniformly over
/// the sphere: sampleLi does not know the receiver's normal, so cosine sampling is not an
/// option there; BSDF sampling with MIS takes care of the cosine.
class InfiniteLight : public Light {
public:
    /// Constant environment of radiance `L`.
    InfiniteLight(const Transform& lightToWorld, Color L);
    /// Environment map `map` (linear RGB), each pixel multiplied by `scale`.
    InfiniteLight(const Transform& lightToWorld, Image map, Color scale);

    /// Records the scene's bounding radius for power().
    void preprocess(Vec3 sceneMin, Vec3 sceneMax) override;
    /// wi by importance (see the class comment), distance = kInfinity, Li = Le(wi).
    std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const override;
    /// Depends on `wi` only (p, lightP and lightN are ignored).
    float pdfLi(Vec3 p, Vec3 wi, Vec3 lightP, Vec3 lightN) const override;
    /// Radiance arriving along world direction `-dir`, i.e. seen by a ray travelling along dir.
    Color Le(Vec3 dir) const override;
    /// A direction wi as sampleLi draws it; the ray travels along -wi from a uniform point on
    /// the scene's bounding disc facing wi: weight Le(wi) * pi R^2 / pdf(wi).
    std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const override;
    bool isInfinite() const override { return true; }
    bool isDelta() const override { return false; }
    /// pi * R^2 * (luminance of Le averaged over the sphere by solid angle), R the scene's
    /// bounding-sphere radius (pbrt-v3's estimate, with a true average); 0 before preprocess.
    float power() const override;
    std::string typeName() const override { return "infinite"; }

    /// True when the light has an image map.
    bool hasMap() const { return m_map.width > 0; }
    /// (s, t) in [0,1)^2 of a unit light-space direction.
    static Vec2 directionToUv(Vec3 wLight);
    /// Unit light-space direction of (s, t).
    static Vec3 uvToDirection(Vec2 st);
    /// Bilinear radiance of the map (or the constant) at (s, t).
    Color lookup(Vec2 st) const;
    /// Solid-angle average of luminance(Le) over the sphere.
    float averageLuminance() const { return m_averageLuminance; }

private:
    void buildDistribution();

    Transform m_lightToWorld;
    Transform m_worldToLight;
    Color m_L;    ///< the constant radiance (no map)
    Image m_map;  ///< empty for a constant light; already multiplied by scale
    std::unique_ptr<Distribution2D> m_distribution;  ///< over (s, t); null without a map
    float m_averageLuminance = 0;
    float m_sceneRadius = 0;
    Vec3 m_sceneCentre;
};

}  // namespace viscache
