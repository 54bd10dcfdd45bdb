#pragma once
// A scene made ready to render: loaded (or the built-in Cornell box), subdivided, its BVH
// built and its camera made. Every command of the command line and the library's API start
// from one.

#include <memory>
#include <string>

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/scene.h"

namespace viscache {

/// How a scene is opened.
struct SceneSetupOptions {
    bool ignoreMissing = false;  ///< absent meshes and textures are warnings, not errors
    int subdivide = 0;           ///< each triangle split into 4^subdivide (scene/subdivide.h)
    int width = 0, height = 0;   ///< image size; 0: the scene's own (the field of view is kept)
    /// What asked for the size, for the film memory check's message ("--res 640x360"); empty:
    /// the scene's Film directive.
    std::string sizeSource;
};

/// A loaded scene with its BVH and camera. The BVH refers to `scene`: a setup does not move.
struct SceneSetup {
    Scene scene;
    std::unique_ptr<EmbreeScene> accel;
    std::unique_ptr<PerspectiveCamera> camera;
    double loadSeconds = 0;   ///< parsing and reading meshes and textures, and subdividing
    double buildSeconds = 0;  ///< the BVH
};

/// Loads `path` (a pbrt-v3 scene or a mesh file; empty: the built-in Cornell box) into
/// `setup` (fresh, and where it will stay) and sets it up. A film of the size asked for that
/// would not fit in memory is refused before the BVH is built.
void openScene(const std::string& path, const SceneSetupOptions& options, SceneSetup* setup);

/// openScene into a new setup.
inline std::unique_ptr<SceneSetup> openScene(const std::string& path,
                                             const SceneSetupOptions& options) {
    auto setup = std::make_unique<SceneSetup>();
    openScene(path, options, setup.get());
    return setup;
}

}  // namespace viscache
