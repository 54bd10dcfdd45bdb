#pragma once
// The Cornell box with a camera and a visibility cache built from its view: the setup of the
// cache and integrator tests that need a real, refined cache.

#include <cstdint>

#include "support/cache_config.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/refinement.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/default_scenes.h"

namespace viscache::test {

struct CornellBoxCache {
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera;
    VisibilityCache cache;

    /// A `size` x `size` camera and a cache of `capacity` records at `mapResolution`, built
    /// (placed and refined) with `seed`.
    CornellBoxCache(int size, uint32_t capacity, int mapResolution, uint64_t seed)
        : camera(scene.camera, size, size), cache(cacheConfig(capacity, mapResolution)) {
        CacheRefiner(accel, cache, seed).build(camera);
    }
};

}  // namespace viscache::test
