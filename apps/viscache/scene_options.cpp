#include "scene_options.h"

#include <fmt/format.h>

#include <charconv>
#include <chrono>

#include "viscache/render/film.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/scene/subdivide.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

namespace viscache::cli {

Scene loadSceneOrDefault(const std::string& path, const CommonOptions& options) {
    Scene scene;
    if (path.empty()) {
        scene = makeCornellBox();
    } else {
        LoadOptions load;
        load.ignoreMissing = options.ignoreMissing;
        scene = loadScene(path, load);
    }
    if (options.subdivide > 0) {
        subdivideScene(scene, options.subdivide);
        info("subdivided {} times: {} triangles", options.subdivide,
             scene.triangleCount());
    }
    return scene;
}

void addFilterOption(CLI::App& cmd, std::string& filter, FilterSampling& sampling) {
    cmd.add_option("--filter", filter,
                   "Pixel filter instead of the scene's PixelFilter, with pbrt-v3's default "
                   "widths")
        ->check(CLI::IsMember({"box", "triangle", "gaussian", "mitchell", "sinc"}));
    cmd.add_option("--filter-sampling", sampling,
                   "splat: each sample weighted into every pixel the filter reaches (pbrt-v3's "
                   "film); importance: offsets drawn from the filter, pixels independent "
                   "(pbrt-v4's)")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, FilterSampling>{{"splat", FilterSampling::kSplat},
                                                  {"importance", FilterSampling::kImportance}}))
        ->default_str("splat");
}

PixelFilter pixelFilterFor(const Scene& scene, const std::string& override) {
    if (override.empty()) return PixelFilter(scene.filter);
    const auto type = parseFilterType(override);
    if (!type)
        throw UsageError(fmt::format("--filter: unknown filter \"{}\" (box, triangle, gaussian, "
                                "mitchell, sinc)",
                                override));
    return PixelFilter(defaultFilter(*type));
}

void addSamplerOption(CLI::App& cmd, std::string& sampler) {
    cmd.add_option("--sampler", sampler,
                   "Sample generator instead of the scene's Sampler (default where the scene "
                   "names none: scrambled Sobol)")
        ->check(CLI::IsMember(samplerNames()));
}

SamplerDesc samplerFor(const Scene& scene, const std::string& override) {
    if (override.empty()) return scene.sampler;
    const SamplerType type = *parseSamplerType(override);  // CLI11 checked the name
    // The scene's own parameters (stratified's strata) where it names the same kind.
    SamplerDesc d = type == scene.sampler.type ? scene.sampler : SamplerDesc{};
    d.type = type;
    d.name = override;
    return d;
}

std::pair<int, int> resolveResolution(const std::string& res, const Scene& scene) {
    if (res.empty()) return {scene.width, scene.height};
    auto x = res.find_first_of("xX");
    int w = 0, h = 0;
    bool ok = x != std::string::npos;
    if (ok) {
        auto r1 = std::from_chars(res.data(), res.data() + x, w);
        auto r2 = std::from_chars(res.data() + x + 1, res.data() + res.size(), h);
        ok = r1.ec == std::errc() && r1.ptr == res.data() + x && r2.ec == std::errc() &&
             r2.ptr == res.data() + res.size();
    }
    // 16384^2 pixels of film need 6 GiB: beyond that it is a typo, not a render.
    constexpr int kMaxSide = 16384;
    if (!ok || w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide)
        throw UsageError("--res " + res + ": expected WIDTHxHEIGHT with sides from 1 to " +
                         std::to_string(kMaxSide) + ", e.g. 640x360");
    return {w, h};
}

std::unique_ptr<SceneSetup> openScene(const std::string& path, const CommonOptions& options,
                                      const std::string& res) {
    using Clock = std::chrono::steady_clock;
    auto setup = std::make_unique<SceneSetup>();
    auto t0 = Clock::now();
    setup->scene = loadSceneOrDefault(path, options);
    auto t1 = Clock::now();
    setup->accel = std::make_unique<EmbreeScene>(setup->scene);
    auto t2 = Clock::now();
    auto [width, height] = resolveResolution(res, setup->scene);
    // Refused here, before anything is rendered, naming what asked for the size.
    requireFilmMemory(width, height,
                      !res.empty() ? "--res " + res
                      : setup->scene.filmLocation.file.empty()
                          ? setup->scene.source
                          : setup->scene.filmLocation.toString());
    setup->camera = std::make_unique<PerspectiveCamera>(setup->scene.camera, width, height);
    setup->loadSeconds = std::chrono::duration<double>(t1 - t0).count();
    setup->buildSeconds = std::chrono::duration<double>(t2 - t1).count();
    return setup;
}

}  // namespace viscache::cli
