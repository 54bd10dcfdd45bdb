#include "viscache/cache/scene_fingerprint.h"

#include <bit>

#include "viscache/util/fnv1a.h"

namespace viscache {

namespace {

/// Feeds `v` to the hash as 4 little-endian bytes (the file format's byte order).
void add32(Fnv1a& h, uint32_t v) {
    const unsigned char bytes[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                                    static_cast<unsigned char>(v >> 16),
                                    static_cast<unsigned char>(v >> 24)};
    h.add(bytes, 4);
}

void add64(Fnv1a& h, uint64_t v) {
    add32(h, uint32_t(v));
    add32(h, uint32_t(v >> 32));
}

}  // namespace

uint64_t sceneFingerprint(const Scene& scene) {
    Fnv1a h;
    add64(h, scene.meshes.size());
    for (const TriangleMesh& mesh : scene.meshes) {
        add64(h, mesh.positions.size());
        for (const Vec3& p : mesh.positions)
            for (int a = 0; a < 3; ++a) add32(h, std::bit_cast<uint32_t>(p[a]));
        add64(h, mesh.indices.size());
        for (uint32_t i : mesh.indices) add32(h, i);
    }
    add64(h, scene.materials.size());
    return h.value();
}

}  // namespace viscache
