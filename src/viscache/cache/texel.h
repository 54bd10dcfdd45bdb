#pragma once
// One texel of a record's map (SPEC 2): the distance of the paper's shadow map with the
// payload of its reflective shadow map, in 16 bytes. Path extension reads all of it for one
// lookup; keeping it in one aligned 16-byte block makes that one cache line, where separate
// distance and payload arrays cost two DRAM misses per lookup.

#include <Imath/half.h>

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "viscache/util/math.h"

namespace viscache {

/// Distance to the first surface along the texel's direction (+inf where the ray escapes),
/// the surface (mesh: its material and light follow from it), the shading normal (octahedral,
/// 2 x 16 bit) and uv. Mesh ids are limited to 65535 (checked when the cache is built).
/// Trivially constructible, so a cache's storage is not written before its maps are.
struct Texel {
    Imath::half distance;
    uint16_t mesh;  ///< Scene::meshes index; kNoTexelId: none (the ray escaped)
    uint16_t normal[2];
    float u, v;
};
static_assert(sizeof(Texel) == 16);
static_assert(std::is_trivially_default_constructible_v<Texel>);

/// Distance of a distance-only map (instant radiosity's per-VPL shadow maps).
using TexelDistance = Imath::half;

/// The distances of a map, wherever they are stored: inside a record's 16-byte texels
/// (stride 8 halves) or in a distance-only map (stride 1). One lookup code serves both.
struct DistanceMap {
    const TexelDistance* base;
    uint32_t stride;
    TexelDistance operator[](int32_t texel) const { return base[size_t(texel) * stride]; }
};

/// Mesh id of a texel whose ray escaped.
inline constexpr uint16_t kNoTexelId = 0xffff;

/// Octahedral encoding of a unit vector into two 16-bit values (Cigolle et al. 2014).
inline void encodeOctahedral(Vec3 n, uint16_t out[2]) {
    float s = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    float x = n.x / s, y = n.y / s;
    if (n.z < 0) {
        float ox = (1.0f - std::abs(y)) * (x >= 0 ? 1.0f : -1.0f);
        float oy = (1.0f - std::abs(x)) * (y >= 0 ? 1.0f : -1.0f);
        x = ox;
        y = oy;
    }
    out[0] = uint16_t(clamp(x * 0.5f + 0.5f, 0.0f, 1.0f) * 65535.0f + 0.5f);
    out[1] = uint16_t(clamp(y * 0.5f + 0.5f, 0.0f, 1.0f) * 65535.0f + 0.5f);
}

/// Inverse of encodeOctahedral, not normalised: enough wherever only the side of the surface
/// matters (the sign of a dot product), and cheaper.
inline Vec3 decodeOctahedralDirection(const uint16_t in[2]) {
    float x = float(in[0]) / 65535.0f * 2.0f - 1.0f, y = float(in[1]) / 65535.0f * 2.0f - 1.0f;
    Vec3 n(x, y, 1.0f - std::abs(x) - std::abs(y));
    if (n.z < 0) {
        n.x = (1.0f - std::abs(y)) * (x >= 0 ? 1.0f : -1.0f);
        n.y = (1.0f - std::abs(x)) * (y >= 0 ? 1.0f : -1.0f);
    }
    return n;
}

/// Inverse of encodeOctahedral (unit length).
inline Vec3 decodeOctahedral(const uint16_t in[2]) {
    float x = float(in[0]) / 65535.0f * 2.0f - 1.0f, y = float(in[1]) / 65535.0f * 2.0f - 1.0f;
    Vec3 n(x, y, 1.0f - std::abs(x) - std::abs(y));
    if (n.z < 0) {
        float ox = (1.0f - std::abs(y)) * (x >= 0 ? 1.0f : -1.0f);
        float oy = (1.0f - std::abs(x)) * (y >= 0 ? 1.0f : -1.0f);
        n.x = ox;
        n.y = oy;
    }
    return normalize(n);
}

}  // namespace viscache
