#include "viscache/render/scene_setup.h"

#include <chrono>

#include "viscache/render/film.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/scene/subdivide.h"
#include "viscache/util/log.h"

namespace viscache {

void openScene(const std::string& path, const SceneSetupOptions& options, SceneSetup* setup) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    if (path.empty()) {
        setup->scene = makeCornellBox();
    } else {
        LoadOptions load;
        load.ignoreMissing = options.ignoreMissing;
        setup->scene = loadScene(path, load);
    }
    if (options.subdivide > 0) {
        subdivideScene(setup->scene, options.subdivide);
        info("subdivided {} times: {} triangles", options.subdivide, setup->scene.triangleCount());
    }
    const auto t1 = Clock::now();
    const Scene& scene = setup->scene;
    const int width = options.width > 0 ? options.width : scene.width;
    const int height = options.height > 0 ? options.height : scene.height;
    // Refused before the BVH is built, naming what asked for the size.
    requireFilmMemory(width, height,
                      !options.sizeSource.empty()       ? options.sizeSource
                      : scene.filmLocation.file.empty() ? scene.source
                                                        : scene.filmLocation.toString());
    setup->accel = std::make_unique<EmbreeScene>(setup->scene);
    setup->camera = std::make_unique<PerspectiveCamera>(scene.camera, width, height);
    setup->loadSeconds = std::chrono::duration<double>(t1 - t0).count();
    setup->buildSeconds = std::chrono::duration<double>(Clock::now() - t1).count();
}

}  // namespace viscache
