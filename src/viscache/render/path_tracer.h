#pragma once
// The reference integrator `path` (SPEC 8): unidirectional path tracing with next-event
// estimation and multiple importance sampling, Russian roulette and the scene's max depth.

#include <memory>
#include <vector>

#include "viscache/accel/embree_scene.h"
#include "viscache/render/integrator.h"
#include "viscache/render/split_tuner.h"
#include "viscache/render/visibility.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/light_sampler.h"

namespace viscache {

/// How direct light is gathered; all three converge to the same image (tests check it).
enum class DirectLighting {
    kMis,        ///< light sampling and BSDF sampling combined by the power heuristic (default)
    kLightOnly,  ///< light sampling; emission is counted only on camera and specular bounces
    kBsdfOnly,   ///< BSDF sampling only (delta lights are then invisible)
};

/// Settings of the path tracer.
struct PathTracerSettings {
    int maxDepth = 5;  ///< bounces; 1 = direct light only (pbrt's maxdepth)
    int rrDepth = 3;   ///< Russian roulette starts after this many bounces
    DirectLighting direct = DirectLighting::kMis;
    /// Spacing of camera samples in pixels for the ray differentials that filter image
    /// textures at the camera's hits (pbrt-v3 uses 1 / sqrt(spp)); 0: no differentials, every
    /// lookup at the finest level.
    float sampleSpacing = 0.0f;
    /// Path splitting: where a path's next ray would be bounce `splitBounce` (mirrors'
    /// bounces not counted, as ExtensionQuery::bounce does not count them), it goes on as
    /// `splitCount` independent continuations that share its throughput, so that the
    /// camera ray and the first bounces, traced once, serve several estimates of the light
    /// beyond. The mean is the same; what it buys depends on what the later bounces cost
    /// (cache-path answers them from the cache, and splits where its bounces get cheap:
    /// CachePathTracer). 1: no splitting, pbrt-v3's estimator; kAutoSplit: chosen between
    /// passes from the render's own variances and times (SplitTuner); 0: the integrator's
    /// default (`path` 1, cache-path CachePathTracer::kDefaultSplitCount: automatic).
    int splitCount = 0;
    int splitBounce = 2;
    static constexpr int kAutoSplit = -1;
};

/// The spacing of camera samples for ray differentials at `spp` samples per pixel: pbrt-v3's
/// 1 / sqrt(spp). A time-limited render does not know its spp (0): 1/8, the floor pbrt-v4
/// puts on it.
float sampleSpacingFor(int spp);

/// Reference path tracer over an Embree scene.
class PathTracer : public Integrator {
public:
    /// `accel` (and its scene) and `camera` must outlive the integrator. `backend` answers
    /// path extensions and shadow tests (null: exact Embree rays); it must outlive it too.
    PathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
               const PathTracerSettings& settings, const VisibilityBackend* backend = nullptr);

    Color samplePixel(float px, float py, Rng& rng) const override;
    /// Traces the batch's paths together (radianceBatch): same samples as samplePixel.
    void sampleBatch(const Vec2* raster, size_t count, Rng* rngs, Color* out) const override;
    std::string name() const override { return "path"; }
    /// Starts collecting the pass's statistics for an automatic split count.
    void beginPass(int pass) override;
    /// Chooses the next pass's split count (automatic splitting).
    void endPass(int pass) override;
    /// The automatic split count's statistics start over.
    void viewChanged() override;
    /// Continuations per path where it splits (PathTracerSettings::splitCount; kAutoSplit).
    int splitCount() const { return m_settings.splitCount; }
    /// Continuations per split path in the next pass (the fixed count, or the automatic
    /// choice so far).
    int splitCountNow() const;
    /// The automatic split count's statistics (null for a fixed count).
    const SplitTuner* splitTuner() const { return m_tuner.get(); }

private:
    class Round;  // one round of a batch's paths (path_tracer.cpp)

    bool splitting() const { return m_tuner || m_settings.splitCount > 1; }
    /// Camera ray i goes through raster[i]: its hit's ray differentials come from the samples
    /// one sample spacing away in x and y (uv_footprint.h's textureLookupPoint).
    void radianceBatch(const Ray* rays, const Vec2* raster, size_t count, Rng* rngs,
                       Color* out) const;

    const Scene& m_scene;
    const PerspectiveCamera& m_camera;
    PathTracerSettings m_settings;
    LightSampler m_lightSampler;
    ExactVisibility m_exact;
    const VisibilityBackend* m_backend;
    std::vector<const Light*> m_infiniteLights;
    // Automatic splitting only: the statistics (fed by concurrent tiles of disjoint pixels)
    // and whether a pass is running (a preview between passes is not counted).
    std::unique_ptr<SplitTuner> m_tuner;
    bool m_collecting = false;
};

}  // namespace viscache
