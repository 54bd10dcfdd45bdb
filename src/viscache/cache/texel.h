#pragma once
// One texel of a record's map (SPEC 2): the distance of the paper's shadow map with the
// payload of its reflective shadow map, in 16 bytes. Path extension reads all of it for one
// lookup; keeping it in one aligned 16-byte block makes that one cache line, where separate
// distance and payload arrays cost two DRAM misses per lookup.

#include <Imath/half.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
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

/// Bits of the entries of a padded distance map that hold no texel (outside the disc and
/// the border): a NaN, never a distance, told apart by a comparison of bits.
inline constexpr uint16_t kNoDistanceBits = 0xffff;

/// A distance map as visibility queries read it: a padded square of side R + 2 (a record's
/// distance copy or a per-VPL shadow map, MapLayout::paddedIndex) holding the disc's texels
/// and kNoDistanceBits everywhere else.
struct DistanceMap {
    const TexelDistance* base;
    uint32_t side;  ///< R + 2
    /// Texel (ix, iy), -1 <= ix, iy <= R.
    TexelDistance at(int ix, int iy) const { return base[size_t(iy + 1) * side + size_t(ix + 1)]; }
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

/// A chunk of texels at once, in Highway lanes with runtime dispatch (the map renderer): the
/// bits of Imath::half(distance[i]) for distances that are positive or +0, +inf included
/// (no sign bit: -0 would come out as +0), and where nx
/// is not null the octahedral codes of the unit normals (nx, ny, nz)[i]
/// (encodeOctahedral) into normal0[i], normal1[i]. The same bits as those conversions.
void encodeTexels(const float* distance, const float* nx, const float* ny, const float* nz,
                  size_t count, uint16_t* halfBits, uint16_t* normal0, uint16_t* normal1);

/// The value of a stored distance, by bit manipulation: Imath's conversion reads a 256 KB
/// table, which path extension's random texel reads keep evicting from the cache.
inline float distanceValue(TexelDistance d) {
    const uint16_t h = d.bits();
    uint32_t bits = uint32_t(h & 0x7fff) << 13;  // exponent and mantissa, shifted into place
    const uint32_t exponent = bits & (0x7c00u << 13);
    bits += (127 - 15) << 23;  // rebias the exponent
    float f;
    if (exponent == (0x7c00u << 13)) {  // infinity or NaN: exponent all ones
        bits += (128 - 16) << 23;
        std::memcpy(&f, &bits, sizeof f);
    } else if (exponent == 0) {  // zero or subnormal: renormalise through a float subtraction
        bits += 1 << 23;
        std::memcpy(&f, &bits, sizeof f);
        f -= 6.103515625e-05f;  // 2^-14
    } else {
        std::memcpy(&f, &bits, sizeof f);
    }
    return h & 0x8000 ? -f : f;
}

/// Inverse of encodeOctahedral, not normalised: enough wherever only the side of the surface
/// matters (the sign of a dot product), and cheaper.
inline Vec3 decodeOctahedralDirection(const uint16_t in[2]) {
    // Multiplications, not divisions by 65535: path extension decodes a normal per vertex.
    constexpr float kScale = 2.0f / 65535.0f;
    float x = float(in[0]) * kScale - 1.0f, y = float(in[1]) * kScale - 1.0f;
    Vec3 n(x, y, 1.0f - std::abs(x) - std::abs(y));
    // The lower hemisphere's fold, (1 - |y|, 1 - |x|) with the signs of x and y, written as a
    // shift by t = -z toward the axes (0 above the equator): no branch on the side, which a
    // random texel's normal would mispredict half the time.
    const float t = std::max(-n.z, 0.0f);
    n.x -= std::copysign(t, x);
    n.y -= std::copysign(t, y);
    return n;
}

/// Inverse of encodeOctahedral (unit length).
inline Vec3 decodeOctahedral(const uint16_t in[2]) {
    Vec3 n = decodeOctahedralDirection(in);
    return n * (1.0f / length(n));
}

}  // namespace viscache
