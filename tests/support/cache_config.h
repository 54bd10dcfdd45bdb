#pragma once
// Small caches for tests: a capacity and a map resolution, the rest the paper's defaults.

#include <cstdint>

#include "viscache/cache/visibility_cache.h"

namespace viscache::test {

inline CacheConfig cacheConfig(uint32_t capacity, int mapResolution) {
    CacheConfig c;
    c.capacity = capacity;
    c.mapResolution = mapResolution;
    return c;
}

}  // namespace viscache::test
