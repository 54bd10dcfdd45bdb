#pragma once
// Paraboloid parameterisation of a record's upper hemisphere (SPEC 3; Heidrich and Seidel's
// dual-paraboloid maps, one half). Directions are in the record's local frame, z = normal.

#include "viscache/util/math.h"

namespace viscache::paraboloid {

/// Map coordinates (u, v) in [-1, 1]^2 of a local direction with d.z >= 0.
inline Vec2 fromDirection(Vec3 d) {
    float s = 1.0f / (1.0f + d.z);
    return {d.x * s, d.y * s};
}

/// Unit local direction of map coordinates with u^2 + v^2 <= 1.
inline Vec3 toDirection(Vec2 uv) {
    float r2 = uv.x * uv.x + uv.y * uv.y;
    float s = 1.0f / (1.0f + r2);
    return {2.0f * uv.x * s, 2.0f * uv.y * s, (1.0f - r2) * s};
}

/// Texel (ix, iy) of an R x R map holding local direction d (d.z >= 0): ((u,v)+1)/2 * R.
inline void texelOf(Vec3 d, int R, int* ix, int* iy) {
    Vec2 uv = fromDirection(d);
    *ix = clamp(int((uv.x + 1.0f) * 0.5f * float(R)), 0, R - 1);
    *iy = clamp(int((uv.y + 1.0f) * 0.5f * float(R)), 0, R - 1);
}

/// Map coordinates of the centre of texel (ix, iy).
inline Vec2 texelCentre(int ix, int iy, int R) {
    return {(float(ix) + 0.5f) * 2.0f / float(R) - 1.0f, (float(iy) + 0.5f) * 2.0f / float(R) - 1.0f};
}

/// True if the texel's centre lies inside the unit disc (texels outside are unused).
inline bool texelInDisc(int ix, int iy, int R) {
    Vec2 c = texelCentre(ix, iy, R);
    return c.x * c.x + c.y * c.y <= 1.0f;
}

/// Solid angle per unit map area at (u, v): |d omega / du dv| = 4 / (1 + r^2)^2.
inline float solidAngleDensity(Vec2 uv) {
    float r2 = uv.x * uv.x + uv.y * uv.y;
    return 4.0f / sqr(1.0f + r2);
}

/// Approximate solid angle covered by texel (ix, iy) of an R x R map.
inline float texelSolidAngle(int ix, int iy, int R) {
    float side = 2.0f / float(R);
    return solidAngleDensity(texelCentre(ix, iy, R)) * side * side;
}

}  // namespace viscache::paraboloid
