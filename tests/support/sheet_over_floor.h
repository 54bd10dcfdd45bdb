#pragma once
// A record 1 m above a floor looking along it (+z), over a sheet 4-5 cm above the floor that
// covers 1.5 < z < 30 for |x| < 2: an occluder just in front of a receiver seen at grazing
// angles, for the cache's visibility tests.

#include <cstdint>

#include "support/cache_config.h"
#include "support/scene_factories.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/map_renderer.h"

namespace viscache::test {

struct SheetOverFloor {
    Scene scene = makeBoxScene({{Vec3(-20, -0.1f, -1), Vec3(20, 0, 30)},
                                {Vec3(-2, 0.04f, 1.5f), Vec3(2, 0.05f, 30)}},
                               Vec3(0, 1, -1), Vec3(0, 0, 5));
    EmbreeScene accel{scene};
    VisibilityCache cache{cacheConfig(1, 128)};
    Vec3 origin{0, 1, 0};
    uint32_t record;  ///< the one record, its map rendered

    SheetOverFloor() : record(cache.addRecord(origin, Vec3(0, 0, 1))) {
        MapRenderer(accel, cache).render(record);
    }
};

}  // namespace viscache::test
