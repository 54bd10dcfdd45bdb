// Writes the seed of fuzz_cache_file: a tiny valid cache file of the built-in Cornell box
// (map resolution 4, capacity 4, two records around a free slot, so the seed covers holes,
// links and placeholders in loading). Usage: make_cache_seed OUT.vcache
// It is a program rather than `viscache cache build` so that the seed stays a few hundred
// bytes and its contents are written down here.

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "viscache/cache/persistence.h"
#include "viscache/scene/default_scenes.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT.vcache\n", argv[0]);
        return 2;
    }
    using namespace viscache;
    const Scene scene = makeCornellBox();
    CacheConfig config;
    config.mapResolution = 4;
    config.capacity = 4;
    config.correlationDirections = 16;
    config.neighbourCandidates = 4;
    VisibilityCache cache(config);
    const uint32_t a = cache.addRecord(Vec3(0.1f, 0.0f, 0.2f), Vec3(0.0f, 1.0f, 0.0f));
    const uint32_t hole = cache.addRecord(Vec3(0.2f, 0.0f, 0.2f), Vec3(0.0f, 1.0f, 0.0f));
    const uint32_t b = cache.addRecord(Vec3(0.3f, 0.5f, 0.0f), Vec3(1.0f, 0.0f, 0.0f));
    const uint32_t texels = cache.layout().texelCount();
    const uint16_t halfOne = 0x3c00;  // distance 1.0 as a half
    for (uint32_t s : {a, hole, b}) {
        std::memset(static_cast<void*>(cache.texels(s)), 0, texels * sizeof(Texel));
        for (uint32_t t = 0; t < texels; ++t)
            std::memcpy(&cache.texels(s)[t].distance, &halfOne, sizeof(halfOne));
        cache.syncDistances(s);
    }
    cache.removeRecord(hole);
    cache.record(a).neighbours[0] = b;
    cache.record(b).neighbours[0] = a;
    cache.record(a).rho = 0.5f;
    cache.record(b).gamma = 0.25f;
    cache.addUtility(b, 3.0f);
    cache.setScale(0.5f);
    saveCache(cache, scene, argv[1]);
    return 0;
}
