#pragma once
// What the public API's handles hold (internal: not installed). The API's .cpp files and the
// Python module reach the library's own types through these.

#include <memory>

#include "viscache/api/viscache.h"
#include "viscache/cache/refinement.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/render/scene_setup.h"

namespace viscache::api {

/// A scene, its BVH and its camera; set up in place (the BVH refers to the scene).
struct Scene::Impl : SceneSetup {};

/// Point i of an array of x, y, z floats.
inline Vec3 pointAt(const float* xyz, size_t i) {
    return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}
/// Normal i of an optional array of them (null: zero, unknown).
inline Vec3 normalAt(const float* xyz, size_t i) { return xyz ? pointAt(xyz, i) : Vec3(); }

/// Refuses an image size other than both sides in 1..kMaxImageSide, or both 0 (the scene's).
void checkImageSize(int width, int height);

/// A cache and the scene it was built for (kept alive by the shared handle).
struct Cache::Impl {
    std::shared_ptr<const Scene::Impl> scene;
    std::unique_ptr<VisibilityCache> cache;
    std::unique_ptr<CacheRefiner> refiner;  ///< made on the first refine()
    uint64_t seed = 1;
    int refineCalls = 0;  ///< seeds each refine() call's utility paths apart
};

}  // namespace viscache::api
