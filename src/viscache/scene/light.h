#pragma once
// Light interface. All directions are world space; pdfs are per unit solid angle at the
// receiving point.

#include <cstdint>
#include <optional>
#include <string>

#include "viscache/util/math.h"

namespace viscache {

/// Result of sampling incident light at a point.
struct LightSample {
    Vec3 wi;             ///< unit direction from the receiver towards the light
    float distance = 0;  ///< to the sampled point (kInfinity for distant/infinite lights)
    Color Li;            ///< incident radiance (for delta lights: intensity / distance^2 etc.)
    float pdf = 0;       ///< solid-angle pdf (1 for delta lights)
    bool delta = false;  ///< point, spot and distant lights: no MIS with BSDF sampling
};

/// A ray leaving a light, for light tracing (instant radiosity's VPLs).
struct EmissionSample {
    Vec3 origin;     ///< where the ray starts (on the light, or on a disc outside the scene)
    Vec3 dir;        ///< unit direction of travel
    /// Power carried by the ray: Le * |cos| / (pdfPos * pdfDir), the light's flux when
    /// summed over samples (divide by the sample count).
    Color weight;
    float pdfPos = 0;  ///< area density of origin (per unit area of the light or the disc)
    float pdfDir = 0;  ///< solid-angle density of dir (1 for distant lights: a delta)
};

/// A light source of the scene.
class Light {
public:
    virtual ~Light() = default;
    /// Called once after loading with the scene bounds (distant/infinite lights need them).
    virtual void preprocess(Vec3 sceneMin, Vec3 sceneMax) { (void)sceneMin; (void)sceneMax; }
    /// Samples a direction towards the light from `p`; `u` in [0,1)^2.
    virtual std::optional<LightSample> sampleLi(Vec3 p, Vec2 u) const = 0;
    /// Solid-angle pdf of sampleLi choosing `wi` from `p`, given that a ray from p along wi
    /// hits this light at `lightP` with geometric normal `lightN` (area lights), or escapes
    /// (infinite lights: lightP/lightN are ignored).
    virtual float pdfLi(Vec3 p, Vec3 wi, Vec3 lightP, Vec3 lightN) const = 0;
    /// Radiance arriving along a ray that escapes the scene in direction `dir` (infinite
    /// lights only; zero for others).
    virtual Color Le(Vec3 dir) const { (void)dir; return {}; }
    /// Radiance emitted from an area light's surface towards `w` at a point with geometric
    /// normal `n` (zero for non-area lights and for the back side of one-sided emitters).
    virtual Color emitted(Vec3 n, Vec3 w) const { (void)n; (void)w; return {}; }
    /// emitted() for a hit on triangle `primId` of the light's mesh (SurfaceHit::primId), with
    /// `ngUnflipped` the hit's unit geometric normal from the winding (SurfaceHit::ng) and `w`
    /// pointing from the light towards the receiver. Area lights orient each triangle's
    /// emitting side separately, which emitted() cannot know; integrators should call this.
    virtual Color emittedAt(uint32_t primId, Vec3 ngUnflipped, Vec3 w) const {
        (void)primId;
        return emitted(ngUnflipped, w);
    }
    /// Samples a ray leaving the light, cosine-weighted about the emitting normal for area
    /// lights, uniform over the sphere (point) or the cone (spot) from a point light's
    /// position; distant and infinite lights start their rays on a disc of the scene's
    /// bounding radius facing the direction (needs preprocess). `uPos`, `uDir` in [0,1)^2.
    /// nullopt where the light cannot be sampled this way (no area, no power).
    virtual std::optional<EmissionSample> sampleLe(Vec2 uPos, Vec2 uDir) const {
        (void)uPos;
        (void)uDir;
        return std::nullopt;
    }
    /// True for lights that light escaping rays (Le is meaningful).
    virtual bool isInfinite() const { return false; }
    /// True for point, spot and distant lights.
    virtual bool isDelta() const = 0;
    /// Approximate emitted power (for choosing lights proportionally); needs preprocess.
    virtual float power() const = 0;
    virtual std::string typeName() const = 0;
};

}  // namespace viscache
