#include "scene_options.h"

#include <fmt/format.h>

#include <charconv>
#include <tuple>

#include "viscache/render/film.h"
#include "viscache/util/error.h"

namespace viscache::cli {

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

std::pair<int, int> parseResolution(const std::string& res) {
    if (res.empty()) return {0, 0};
    auto x = res.find_first_of("xX");
    int w = 0, h = 0;
    bool ok = x != std::string::npos;
    if (ok) {
        auto r1 = std::from_chars(res.data(), res.data() + x, w);
        auto r2 = std::from_chars(res.data() + x + 1, res.data() + res.size(), h);
        ok = r1.ec == std::errc() && r1.ptr == res.data() + x && r2.ec == std::errc() &&
             r2.ptr == res.data() + res.size();
    }
    if (!ok || w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
        throw UsageError("--res " + res + ": expected WIDTHxHEIGHT with sides from 1 to " +
                         std::to_string(kMaxImageSide) + ", e.g. 640x360");
    return {w, h};
}

std::unique_ptr<SceneSetup> openScene(const std::string& path, const CommonOptions& options,
                                      const std::string& res) {
    SceneSetupOptions o;
    o.ignoreMissing = options.ignoreMissing;
    o.subdivide = options.subdivide;
    std::tie(o.width, o.height) = parseResolution(res);  // a typo is reported before the load
    if (!res.empty()) o.sizeSource = "--res " + res;
    return viscache::openScene(path, o);
}

}  // namespace viscache::cli
