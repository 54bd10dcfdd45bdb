#pragma once
// `ir` (SPEC 8, paper 4.1): instant radiosity. Each frame traces light paths that deposit
// virtual point lights (VPLs), then lights every pixel's first diffuse or glossy camera
// vertex from all of them, with visibility from exact rays, from one paraboloid shadow map
// per VPL (the paper's reference) or from the visibility cache; direct light is gathered as
// `path` does. Frames accumulate progressively, each with new VPLs.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viscache/cache/map_renderer.h"
#include "viscache/cache/query.h"
#include "viscache/render/film.h"
#include "viscache/render/frame_refinement.h"
#include "viscache/render/integrator.h"
#include "viscache/render/pixel_end_answers.h"
#include "viscache/render/vpl.h"
#include "viscache/scene/sampler.h"
#include "viscache/scene/camera.h"
#include "viscache/util/frame.h"

namespace viscache {

/// Where the visibility between a shading point and a VPL comes from.
enum class VplVisibility {
    kExact,      ///< one Embree occlusion ray per pixel and VPL
    kShadowMap,  ///< one paraboloid distance map per VPL and frame, looked up per pixel
    kCache,      ///< the 3 records with the highest w to the VPL, w-weighted (SPEC 7)
};

/// "exact", "shadowmap" or "cache".
std::string toString(VplVisibility v);
/// Inverse of toString; nullopt for anything else.
std::optional<VplVisibility> parseVplVisibility(const std::string& s);

/// Default of InstantRadiositySettings::clamp.
inline constexpr float kDefaultVplClamp = 0.01f;

/// Settings of instant radiosity.
struct InstantRadiositySettings {
    int vplPaths = 500;  ///< light paths traced per frame (each deposits VPLs at its bounces)
    /// Each pixel's stream per frame (scene/sampler.h); independent random numbers unless set.
    SamplerDesc sampler = {SamplerType::kRandom, "random"};
    /// Ray differentials at the camera's hits, as PathTracerSettings::sampleSpacing.
    float sampleSpacing = 0.0f;
    /// Bounces of the camera paths the estimate covers, as `path`'s max depth: VPLs sit at
    /// light-path bounces 1 .. maxDepth - 1; 1 gives direct light only.
    int maxDepth = 5;
    /// Geometry-term clamping: G = cos cos / max(d^2, (clamp * r)^2), r the radius of the
    /// scene's bounding sphere: VPLs closer than clamp * r to a pixel light it as if they
    /// were at that distance (the usual bias against VPL splotches). 0 turns it off.
    float clamp = kDefaultVplClamp;
    VplVisibility visibility = VplVisibility::kExact;
    int mapResolution = 128;  ///< shadow-map mode: R of the per-VPL maps (the cache's default)
    int refineSteps = 1;      ///< cache mode: refinement steps per frame (from the second on)
    float utilityDecay = 0.5f;  ///< cache mode: utility is multiplied by this per frame
    /// Tests: every VPL is visible from every pixel in front of it (no visibility queries).
    bool assumeVisible = false;
    /// Cache mode: a tile keeps records' answers for the VPLs that ask them next (the
    /// answers are the same; false asks every record anew, for tests and measurements).
    bool reuseRecordAnswers = true;
    /// Cache mode: a VPL that none of its records sees takes its visibility from each
    /// pixel's own record instead (the one with the highest w), where that record captures
    /// the VPL's direction (render/pixel_end_answers.h).
    bool pixelEnd = true;
};

/// Wall time of a frame's phases in seconds (summed over frames by the integrator).
struct IrTimings {
    double refine = 0;   ///< cache refinement steps (cache mode)
    double vpls = 0;     ///< light tracing
    double maps = 0;     ///< per-VPL shadow maps (shadow-map mode)
    double assign = 0;   ///< choosing each VPL's records (cache mode)
    double primary = 0;  ///< camera vertices and direct light
    double shade = 0;    ///< every pixel against every VPL, visibility included
    double total() const { return refine + vpls + maps + assign + primary + shade; }
    IrTimings& operator+=(const IrTimings& o);
};

/// Instant radiosity over an Embree scene.
class InstantRadiosity : public Integrator {
public:
    /// Pixels shaded together against each VPL: tiles of 64 x 64 (smaller only where the
    /// image has too few tiles for the threads), so a VPL's maps are fetched once per tile.
    static constexpr int kTileSize = 64;

    /// `accel`, `camera` and (cache mode: required) `cache` must outlive the integrator; the
    /// cache is refined in place.
    InstantRadiosity(const EmbreeScene& accel, const PerspectiveCamera& camera,
                     const InstantRadiositySettings& settings, VisibilityCache* cache,
                     uint64_t seed);
    ~InstantRadiosity() override;

    /// Prepares frame `pass`: refinement (cache mode), new VPLs, their shadow maps or records.
    void beginPass(int pass) override;
    /// Shades the frame in tiles, VPLs in the outer loop of each tile.
    bool renderPass(int pass, uint64_t seed, Film& film,
                    std::atomic<uint64_t>& nonFinite) override;
    /// One pixel against the current frame's VPLs (the same kernel, a tile of one pixel).
    Color samplePixel(float px, float py, Rng& rng) const override;
    std::string name() const override { return "ir"; }
    const FrameRefinement* refinement() const override { return m_refinement.get(); }

    const InstantRadiositySettings& settings() const { return m_settings; }
    /// Phase times summed over the frames rendered so far.
    const IrTimings& timings() const { return m_timings; }
    int frames() const { return m_frames; }
    /// VPLs of the current frame.
    const std::vector<Vpl>& vpls() const { return m_vpls; }
    /// VPLs summed over frames.
    uint64_t totalVpls() const { return m_totalVpls; }
    /// Cache mode: pixel-VPL queries no assigned record captured (counted as occluded).
    uint64_t uncapturedQueries() const { return m_uncaptured.load(); }

    /// The first diffuse or glossy vertex of a pixel's camera path in a frame, and what the
    /// camera sees besides the VPLs' light (emission on the way, direct light).
    struct ShadingPoint {
        Vec3 p, ng, ns;  ///< normals on the side the camera sees
        Frame frame;
        Vec3 woLocal;
        TexCoord uv;  ///< with the camera's footprint where the settings ask for one
        const Material* material = nullptr;  ///< null: nothing to light from VPLs
        Color beta;      ///< throughput of the specular chain from the camera
        Color diffuse;   ///< Lambertian: beta * albedo / pi
        bool lambertian = false;
        Color base;      ///< emission seen and direct light
    };

private:
    /// A tile's pixels as structure of arrays, and what its VPL loop accumulates
    /// (render/ir_shading.cpp).
    struct Tile;

    // Camera vertices and direct light (render/ir_primary.cpp).
    struct DirectSample;
    struct PrimaryScratch;
    /// The pass's camera vertices (placed by the film's pixel filter) and their direct
    /// light, into m_points and m_samplePoints: blocks of pixels, each step's rays traced as one
    /// stream.
    void primaryPass(int pass, uint64_t seed, const Film& film);
    void primaryBlock(int x0, int x1, int y0, int y1, const Film& film, int pass, uint64_t seed,
                      PrimaryScratch& scratch);
    /// The camera ray through (px, py) to the first vertex ir lights (false: none).
    bool primaryVertex(float px, float py, Rng& rng, ShadingPoint* sp) const;
    /// primaryVertex once the camera ray's first hit is known (`found`, `hit`); the ray went
    /// through the sample at `raster` (its hit's ray differentials come from there).
    bool followCameraRay(Ray ray, bool found, SurfaceHit hit, Vec2 raster, Rng& rng,
                         ShadingPoint* sp) const;
    /// Direct light at a camera vertex: light sampling and BSDF sampling with MIS.
    Color directLight(const ShadingPoint& sp, Rng& rng) const;
    /// directLight's random choices and rays, before the rays are traced ...
    DirectSample sampleDirect(const ShadingPoint& sp, Rng& rng) const;
    /// ... and its light once they are (`blocked`: the shadow ray; `found`, `hit`: the
    /// BSDF ray's first hit).
    Color finishDirect(const ShadingPoint& sp, const DirectSample& d, bool blocked, bool found,
                       SurfaceHit hit, Rng& rng) const;
    /// Indirect light of `count` pixels (a tile) from every VPL of the frame, VPLs in the
    /// outer loop; out[i] for points[i].
    void shade(const ShadingPoint* points, int count, Color* out) const;
    /// One VPL's G times visibility (tile.GV) from the cache's records (their answers held
    /// in the tile's memo); returns the lit pixels no record captured.
    uint64_t cacheVisibility(uint32_t v, Tile& tile) const;
    /// The same from exact rays (one occlusion stream per batch of lit pixels) ...
    void rayVisibility(uint32_t v, Tile& tile) const;
    /// ... from the VPL's shadow map ...
    void shadowMapVisibility(uint32_t v, Tile& tile) const;
    /// ... or with every VPL taken as visible (InstantRadiositySettings::assumeVisible).
    void allVisible(Tile& tile) const;
    /// cacheVisibility's answers from the pixels' own records for unseen VPL `unseen`
    /// (m_unseen), into tile.fromPixels (-1 where a pixel's record does not capture it);
    /// true if some lit pixel is left without an answer: then tile.litLeft holds the G of
    /// those pixels (0 elsewhere) and tile.litChunks the chunks that hold them, for the
    /// VPL's own records.
    bool answerFromPixels(Tile& tile, int unseen) const;
    /// tile.visibility from tile.fromPixels where that has an answer.
    void mergePixelAnswers(Tile& tile) const;
    /// VPL v's light, weighted by tile.GV, added to the tile's sums (Lambertian pixels in
    /// lanes; glossy pixels and glossy VPLs through their BSDFs).
    void addVplLight(uint32_t v, const ShadingPoint* points, int count, Tile& tile) const;

    const EmbreeScene& m_accel;
    const Scene& m_scene;
    const PerspectiveCamera& m_camera;
    InstantRadiositySettings m_settings;
    VisibilityCache* m_cache;
    uint64_t m_seed;
    LightSampler m_lightSampler;
    std::vector<const Light*> m_infiniteLights;
    float m_minDistanceSquared = 0;

    std::unique_ptr<FrameRefinement> m_refinement;  // cache mode
    std::unique_ptr<MapLayout> m_mapLayout;          // shadow-map mode
    std::unique_ptr<MapRenderer> m_mapRenderer;
    std::vector<TexelDistance> m_maps;  // shadow-map mode: one map per VPL, reused per frame
    std::vector<Frame> m_mapFrames;
    std::vector<AssignedRecords> m_records;  // cache mode: per VPL
    UnseenVpls m_unseen;                     // cache mode: the VPLs their records do not see
    std::vector<Color> m_vplColor;  // Lambertian VPLs: power * albedo / pi

    std::vector<Vpl> m_vpls;
    std::vector<uint32_t> m_vplOrder;    // the order in which shade visits the VPLs
    std::vector<ShadingPoint> m_points;  // per pixel, this frame
    std::vector<Film::SamplePoint> m_samplePoints;  // per pixel: where its sample lies, its weight
    IrTimings m_timings;
    int m_frames = 0;
    uint64_t m_totalVpls = 0;
    mutable std::atomic<uint64_t> m_uncaptured{0};
};

}  // namespace viscache
