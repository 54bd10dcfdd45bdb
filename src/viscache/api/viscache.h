#pragma once
// viscache's public C++ API: load a scene, build, refine, save and load a visibility cache,
// ask it for the visibility between point pairs, and render images with any integrator.
//
// This header is the installed, stable interface (`find_package(viscache)`, target
// `viscache::viscache`); it includes only the standard library. Everything else under
// viscache/ is internal and may change between versions. docs/api.md has a complete example.
//
// Errors are thrown as std::runtime_error whose what() names the file, line and problem
// ("scene.pbrt:12:5: unknown shape 'nurbs'"), as the command line prints them.
// Objects are safe to use from several threads at once where their methods are const.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace viscache::api {

/// The library's version, "MAJOR.MINOR.PATCH".
std::string version();
/// The SIMD target the library's own kernels dispatch to on this CPU ("AVX3", "AVX2", ...).
std::string simdTarget();
/// Silences (true) or restores (false) the library's informational messages and warnings
/// on stderr, process-wide. Errors are thrown, never printed.
void setQuiet(bool quiet);

/// How a scene is loaded.
struct SceneOptions {
    /// Referenced files that are absent become warnings (missing meshes are skipped, missing
    /// textures fall back to a constant) instead of errors. Default: an error.
    bool ignoreMissing = false;
    /// Each triangle is split into 4^subdivide by its edge midpoints (the surfaces do not
    /// change). Default 0. A level whose mesh would not fit in memory is refused.
    int subdivide = 0;
    /// Image size in pixels; 0 (the default) keeps the scene's own. The field of view is kept.
    int width = 0, height = 0;
};

/// A loaded scene with its BVH and camera. Copies share the same scene (cheap, immutable).
class Scene {
public:
    /// Loads a pbrt-v3 scene or a bare mesh file (OBJ, PLY, glTF).
    static Scene load(const std::string& path, const SceneOptions& options = {});
    /// The built-in Cornell box (the command line's default scene).
    static Scene cornellBox(const SceneOptions& options = {});

    int width() const;                  ///< image width in pixels
    int height() const;                 ///< image height in pixels
    size_t triangles() const;           ///< triangles after subdivision
    int pixelSamples() const;           ///< the scene's samples per pixel (its Sampler)
    int maxDepth() const;               ///< the scene's maximum path depth (its Integrator)
    const std::string& source() const;  ///< the file it came from, or "<builtin:cornell-box>"

    struct Impl;
    const Impl& impl() const { return *m_impl; }  ///< internal: for the library's own use
    const std::shared_ptr<const Impl>& shared() const { return m_impl; }  ///< internal

private:
    explicit Scene(std::shared_ptr<const Impl> impl) : m_impl(std::move(impl)) {}
    std::shared_ptr<const Impl> m_impl;
};

/// How a cache is built (SPEC 2-6; the command line's `cache build` options).
struct CacheOptions {
    uint32_t records = 4000;  ///< records (each one paraboloid distance map)
    int mapResolution = 128;  ///< side of a record's map in texels
    float alpha = 0.5f;       ///< the importance's balance of utility and correlation (paper 4)
    uint64_t seed = 1;        ///< the same seed builds the same cache
};

/// A visibility cache built for one scene from its camera. Movable, not copyable (a moved-from
/// Cache may only be assigned to or destroyed). visibility() and save() may run on several
/// threads at once; refine() and renders that use the cache change it, so nothing else may
/// use it meanwhile.
class Cache {
public:
    /// Places `options.records` records from the scene camera's paths and renders their maps.
    static Cache build(const Scene& scene, const CacheOptions& options = {});
    /// Reads a cache file written by save() (or `viscache cache build`) for `scene`; throws
    /// if the file is damaged or was built for another scene.
    static Cache load(const std::string& path, const Scene& scene);
    Cache(Cache&&) noexcept;
    Cache& operator=(Cache&&) noexcept;
    ~Cache();

    /// Runs `steps` progressive refinement steps (paper 4: each moves the least important
    /// record to where the camera's paths need one), with the camera's utility gathered
    /// every 10 steps as a renderer would between frames.
    void refine(int steps);
    /// Writes the cache to `path` (docs/cache_file_format.md).
    void save(const std::string& path) const;

    size_t records() const;  ///< live records
    size_t bytes() const;    ///< memory allocated for the whole capacity
    int mapResolution() const;

    /// Visibility between point pairs from the records at both ends (SPEC 6): out[i] in [0, 1]
    /// is the fraction of the pair's filtered answers that see through, -1 where no record
    /// captures the pair. a, b: `count` points as x, y, z floats; aNormals, bNormals: their
    /// surface normals (null: unknown, which weighs records by distance alone). Thread-safe.
    void visibility(const float* a, const float* b, size_t count, float* out,
                    const float* aNormals = nullptr, const float* bNormals = nullptr) const;

    struct Impl;
    Impl& impl() const { return *m_impl; }  ///< internal: for the library's own use

private:
    explicit Cache(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// Exact visibility between point pairs by Embree shadow rays: out[i] is 1 where nothing lies
/// between a[i] and b[i], else 0 (points and normals as in Cache::visibility; with normals,
/// each end is lifted off its surface on the side facing the other, as the renderer does).
void exactVisibility(const Scene& scene, const float* a, const float* b, size_t count, float* out,
                     const float* aNormals = nullptr, const float* bNormals = nullptr);

/// Points on the surfaces the camera sees: vertices of camera paths (bounces 1 to 3).
struct SurfacePoints {
    std::vector<float> points;   ///< x, y, z per point
    std::vector<float> normals;  ///< the geometric normal per point, facing the incoming ray
    size_t size() const { return points.size() / 3; }
};
/// Up to `count` such points, the same ones for the same seed.
SurfacePoints cameraPathPoints(const Scene& scene, size_t count, uint64_t seed = 0);

/// Where a render stands, for RenderOptions::progress.
struct RenderProgress {
    int passes = 0;       ///< samples per pixel done
    int totalPasses = 0;  ///< samples per pixel asked for (0 with a time limit)
    double seconds = 0;   ///< wall time since the render began
};

/// What to render and how. Defaults are the command line's `render` defaults.
struct RenderOptions {
    std::string integrator = "path";  ///< "path", "cache-path" or "ir"
    int spp = 0;                      ///< samples per pixel; 0: the scene's (or timeLimit)
    double timeLimit = 0;             ///< seconds instead of a sample count (0: none)
    uint64_t seed = 0;                ///< the same seed gives the same image
    int maxDepth = -1;                ///< maximum bounces; negative: the scene's
    int threads = 0;                  ///< worker threads (at most 4096); 0: every core
    /// Image size in pixels, 1 to 16384 a side; 0 (the default): the scene's (SceneOptions).
    /// The field of view is kept.
    int width = 0, height = 0;
    /// cache-path, and ir with irVisibility "cache": the cache to use (it must be the
    /// scene's, and outlive the render). The render refines it, so no other thread may use it
    /// meanwhile. Null: a cache is built with CacheOptions' defaults.
    Cache* cache = nullptr;
    int cacheFromBounce = 2;  ///< cache-path: cached extensions from this bounce on
    /// path and cache-path: each path goes on as this many independent continuations from
    /// the first bounce cache-path answers unchecked (`path`: bounce 2), 1 to 64; kAutoSplit:
    /// a count chosen between passes from the render's own variances and times (not
    /// repeated bit for bit by the same seed); 0: each integrator's default (cache-path
    /// kAutoSplit, path 1). docs/design.md has what it buys.
    int split = 0;
    static constexpr int kAutoSplit = -1;
    /// cache-path: refinement steps between passes; negative: a tenth of the time for the
    /// first 16 passes, then less as the view stays (kShare * 16 / k at the k-th pass).
    /// ir with cache visibility: per frame (negative: 1).
    int refineSteps = -1;
    std::string irVisibility = "exact";  ///< ir: "exact", "shadowmap" or "cache"
    int vpls = 500;                      ///< ir: light paths per frame
    /// Called after every pass on the rendering thread. May be empty.
    std::function<void(const RenderProgress&)> progress;
    /// When it becomes true the render finishes the pass under way and returns what it has.
    const std::atomic<bool>* stop = nullptr;
};

/// A rendered image: linear RGB floats, row-major from the top row, 3 per pixel.
struct Image {
    int width = 0, height = 0;
    std::vector<float> rgb;    ///< width * height * 3
    int spp = 0;               ///< samples per pixel it holds
    double seconds = 0;        ///< wall time of its passes
    bool interrupted = false;  ///< stopped by RenderOptions::stop
};

/// Renders `scene` from its camera with `options`; throws on bad options.
Image render(const Scene& scene, const RenderOptions& options = {});

/// Writes `rgb` (width * height * 3 linear floats, row-major from the top) to `path`: EXR
/// keeps the floats, PNG and other 8-bit formats get the sRGB curve. Throws naming the file.
void writeImage(const std::string& path, int width, int height, const float* rgb);

}  // namespace viscache::api
