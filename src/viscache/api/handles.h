#pragma once
// What the public API's handles hold (internal: not installed). The API's .cpp files and the
// Python module reach the library's own types through these.

#include <memory>

#include "viscache/accel/embree_scene.h"
#include "viscache/api/viscache.h"
#include "viscache/cache/refinement.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/scene.h"

namespace viscache::api {

/// A scene, its BVH and its camera; built in place (the BVH refers to the scene).
struct Scene::Impl {
    viscache::Scene scene;
    std::unique_ptr<EmbreeScene> accel;
    std::unique_ptr<PerspectiveCamera> camera;
};

/// A cache and the scene it was built for (kept alive by the shared handle).
struct Cache::Impl {
    std::shared_ptr<const Scene::Impl> scene;
    std::unique_ptr<VisibilityCache> cache;
    std::unique_ptr<CacheRefiner> refiner;  ///< made on the first refine()
    uint64_t seed = 1;
    int refineCalls = 0;  ///< seeds each refine() call's utility paths apart
};

}  // namespace viscache::api
