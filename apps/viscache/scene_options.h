#pragma once
// Scene loading shared by the subcommands.

#include <string>
#include <utility>

#include "commands.h"
#include "viscache/scene/scene.h"

namespace viscache::cli {

/// Loads `path` (the built-in Cornell box when empty) with the common options.
Scene loadSceneOrDefault(const std::string& path, const CommonOptions& options);

/// Parses "WxH" (empty: the scene's own resolution); an Error names the bad value.
std::pair<int, int> resolveResolution(const std::string& res, const Scene& scene);

}  // namespace viscache::cli
