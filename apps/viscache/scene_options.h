#pragma once
// Scene loading shared by the subcommands.

#include <memory>
#include <string>
#include <utility>

#include "commands.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/render/film.h"
#include "viscache/render/scene_setup.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/scene.h"

namespace viscache::cli {

/// Adds --filter NAME to `cmd` (a pixel filter in place of the scene's PixelFilter) and
/// --filter-sampling splat|importance (how the film uses it).
void addFilterOption(CLI::App& cmd, std::string& filter, FilterSampling& sampling);
/// The scene's pixel filter, or the filter `override` names with pbrt-v3's defaults for it
/// (empty: the scene's); an Error names an unknown filter.
PixelFilter pixelFilterFor(const Scene& scene, const std::string& override);

/// Adds --sampler NAME to `cmd`: a sample generator in place of the scene's Sampler.
void addSamplerOption(CLI::App& cmd, std::string& sampler);
/// The scene's sampler, or the one `override` names with pbrt-v3's defaults (empty: the
/// scene's).
SamplerDesc samplerFor(const Scene& scene, const std::string& override);

/// Parses "WxH" (empty: {0, 0}, the scene's own resolution); a UsageError names a bad value.
std::pair<int, int> parseResolution(const std::string& res);

/// Loads `path` (the built-in Cornell box when empty) with the common options and sets it up
/// at resolution `res` ("WxH"; empty: the scene's own).
std::unique_ptr<SceneSetup> openScene(const std::string& path, const CommonOptions& options,
                                      const std::string& res = "");

}  // namespace viscache::cli
