// The API's render(): the command line's `render` for one image into memory, with a progress
// callback and a stop flag instead of a terminal and signals.
#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <optional>

#include "viscache/api/handles.h"
#include "viscache/render/film.h"
#include "viscache/render/integrator_factory.h"
#include "viscache/render/progressive.h"
#include "viscache/util/error.h"

namespace viscache::api {

namespace {

/// The command line's --res limit: a film side beyond it is a typo, not a render.
constexpr int kMaxImageSide = 16384;
/// More worker threads than this is a typo (each one gets an arena slot).
constexpr int kMaxThreads = 4096;

/// The integrator settings `o` describes (checked by checkOptions).
IntegratorSettings integratorSettings(const RenderOptions& o, const PathTracerSettings& path,
                                      const SamplerDesc& sampler) {
    IntegratorSettings s;
    s.kind = *parseIntegratorKind(o.integrator);
    s.path = path;
    static_assert(RenderOptions::kAutoSplit == PathTracerSettings::kAutoSplit);
    s.path.splitCount = o.split;  // 0: each integrator's default
    s.backend.fromBounce = o.cacheFromBounce;
    s.refineSteps = o.refineSteps;
    VplChoices vpls;
    vpls.paths = o.vpls;
    vpls.visibility = *parseVplVisibility(o.irVisibility);
    // Shadow maps as fine as the cache's maps, as the command line makes them.
    const int mapResolution = o.cache ? o.cache->mapResolution() : CacheConfig{}.mapResolution;
    s.ir = irSettingsFor(vpls, path, sampler, mapResolution, o.refineSteps);
    return s;
}

void checkOptions(const RenderOptions& o) {
    if (!parseIntegratorKind(o.integrator))
        throw Error("integrator " + o.integrator + ": expected path, cache-path or ir");
    if (!parseVplVisibility(o.irVisibility))
        throw Error("irVisibility " + o.irVisibility + ": expected exact, shadowmap or cache");
    if (o.cacheFromBounce < 1 || o.cacheFromBounce > 2)
        throw Error(fmt::format("cacheFromBounce {}: expected 1 or 2", o.cacheFromBounce));
    if ((o.split < 0 && o.split != RenderOptions::kAutoSplit) || o.split > 64)
        throw Error(fmt::format(
            "split {}: expected 1 to 64 (0: the integrator's default, {}: automatic)", o.split,
            RenderOptions::kAutoSplit));
    if (o.spp < 0 || o.spp > (1 << 24))
        throw Error(fmt::format("spp {}: expected 0 to {}", o.spp, 1 << 24));
    if (!(o.timeLimit >= 0)) throw Error(fmt::format("timeLimit {}: expected >= 0", o.timeLimit));
    if (o.threads < 0) throw Error(fmt::format("threads {}: expected >= 0", o.threads));
    if (o.vpls < 1) throw Error(fmt::format("vpls {}: expected at least 1", o.vpls));
    if (o.maxDepth > 100000) throw Error(fmt::format("maxDepth {}: at most 100000", o.maxDepth));
    if ((o.width == 0) != (o.height == 0) || o.width < 0 || o.height < 0 ||
        o.width > kMaxImageSide || o.height > kMaxImageSide)
        throw Error(
            fmt::format("image size {}x{}: give both sides, from 1 to {} (or both 0 for "
                        "the scene's)",
                        o.width, o.height, kMaxImageSide));
    if (o.threads > kMaxThreads)
        throw Error(fmt::format("threads {}: at most {}", o.threads, kMaxThreads));
}

Image renderHere(const Scene& handle, const RenderOptions& o) {
    const Scene::Impl& s = handle.impl();
    PathTracerSettings path;
    path.maxDepth = o.maxDepth >= 0 ? o.maxDepth : s.scene.maxDepth;
    const int spp = o.spp > 0 ? o.spp : (o.timeLimit > 0 ? 0 : s.scene.pixelSamples);
    path.sampleSpacing = sampleSpacingFor(spp);

    // A cache of the default size where the integrator needs one and none was given.
    const IntegratorSettings settings = integratorSettings(o, path, s.scene.sampler);
    std::optional<Cache> ownCache;
    VisibilityCache* cache = nullptr;
    if (settings.needsCache()) {
        if (!o.cache) {
            CacheOptions defaults;
            defaults.seed = o.seed;  // as `viscache render` builds its cache
            ownCache.emplace(Cache::build(handle, defaults));
        }
        Cache& c = o.cache ? *o.cache : *ownCache;
        if (c.impl().scene != handle.shared())
            throw Error("render: the cache was built or loaded for another Scene object");
        cache = c.impl().cache.get();
    }
    // The scene's camera, or the same view at the size asked for.
    std::optional<PerspectiveCamera> resized;
    if (o.width > 0 && (o.width != s.camera->width() || o.height != s.camera->height()))
        resized.emplace(s.scene.camera, o.width, o.height);  // the film checks its memory
    const PerspectiveCamera& camera = resized ? *resized : *s.camera;
    std::unique_ptr<Integrator> integrator =
        makeIntegrator(settings, *s.accel, camera, cache, o.seed);

    ProgressiveSettings progressive;
    progressive.maxPasses = spp;
    progressive.timeLimit = o.timeLimit;
    progressive.seed = o.seed;
    progressive.sampler = s.scene.sampler;
    progressive.showProgress = false;
    const auto start = std::chrono::steady_clock::now();
    auto report = [&](int passes) {
        if (!o.progress) return;
        RenderProgress p;
        p.passes = passes;
        p.totalPasses = spp;
        p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        o.progress(p);
    };
    // beforePass(k) follows pass k - 1: it reports the passes done so far.
    progressive.beforePass = [&](int pass, Film&) {
        if (pass > 0) report(pass);
    };
    Film film(camera.width(), camera.height(), PixelFilter(s.scene.filter));
    const RenderStats stats = renderProgressive(*integrator, film, progressive, o.stop);
    report(stats.passes);

    const viscache::Image pixels = film.toImage();
    Image image;
    image.width = pixels.width;
    image.height = pixels.height;
    image.rgb.resize(pixels.pixels.size() * 3);
    for (size_t i = 0; i < pixels.pixels.size(); ++i) {
        image.rgb[3 * i] = pixels.pixels[i].r;
        image.rgb[3 * i + 1] = pixels.pixels[i].g;
        image.rgb[3 * i + 2] = pixels.pixels[i].b;
    }
    image.spp = film.samplesPerPixel();
    image.seconds = stats.seconds;
    image.interrupted = stats.interrupted;
    return image;
}

}  // namespace

Image render(const Scene& scene, const RenderOptions& options) {
    checkOptions(options);
    if (options.threads == 0) return renderHere(scene, options);
    tbb::task_arena arena(options.threads);
    return arena.execute([&] { return renderHere(scene, options); });
}

void writeImage(const std::string& path, int width, int height, const float* rgb) {
    if (width <= 0 || height <= 0)
        throw Error(fmt::format("{}: image size {}x{} is empty", path, width, height));
    viscache::Image image;
    image.width = width;
    image.height = height;
    image.pixels.resize(size_t(width) * size_t(height));
    for (size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] = Color(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    viscache::writeImage(image, path);
}

}  // namespace viscache::api
