#pragma once
// Locating the shared pbrt test scenes (../shared/scenes, or $VISCACHE_SCENES).

#include <optional>
#include <string>

namespace viscache::test {

/// Directory holding the shared scenes, or nullopt when absent (a user's clone has none).
std::optional<std::string> scenesDirectory();

/// Path of `../shared/scenes/NAME/FILE`, or nullopt when the scene folder is absent.
std::optional<std::string> sharedScene(const std::string& name,
                                       const std::string& file = "scene.pbrt");

}  // namespace viscache::test

/// Skips the current test with a clear message when a shared scene is absent.
#define VISCACHE_REQUIRE_SCENE(var, name)                                              \
    auto var##_opt = ::viscache::test::sharedScene(name);                              \
    if (!var##_opt) GTEST_SKIP() << "shared scene '" << name                          \
                                 << "' not found (set VISCACHE_SCENES to its folder)"; \
    const std::string var = *var##_opt
