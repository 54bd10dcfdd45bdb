#pragma once
// The compact texel payload of a record's map (SPEC 2): the paper's reflective shadow map.
// Distances are kept in their own array (the hot data of visibility queries); the payload
// with shading normal, material and uv is only read by path extension.

#include <Imath/half.h>

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "viscache/util/math.h"

namespace viscache {

/// Distance to the first surface along a texel's direction; +inf where the ray escapes.
using TexelDistance = Imath::half;

/// Shading normal (octahedral, 2 x 16 bit), material, surface (mesh) and uv (2 x half):
/// 12 bytes. Mesh and material ids are limited to 65535 (checked when the cache is built).
/// Trivially constructible, so a cache's storage is not written before its maps are.
struct TexelPayload {
    uint16_t normal[2];
    uint16_t material;  ///< Scene::materials index; kNoTexelId: none (the ray escaped)
    uint16_t mesh;      ///< Scene::meshes index (emission, light id); kNoTexelId: none
    Imath::half u, v;
};
static_assert(sizeof(TexelPayload) == 12);
static_assert(std::is_trivially_default_constructible_v<TexelPayload>);

/// Material or mesh id of a texel whose ray escaped.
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
