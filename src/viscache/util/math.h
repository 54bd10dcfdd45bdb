#pragma once
// Small vector and colour types used everywhere. Plain structs, float precision: the renderer
// works in float like Embree; transforms parsed from files are kept in double (transform.h).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace viscache {

/// The largest float below 1: samples are kept in [0, 1).
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInv2Pi = 0.15915494309189533577f;
inline constexpr float kInv4Pi = 0.07957747154594766788f;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// 2D vector (texture coordinates, sample pairs).
struct Vec2 {
    float x = 0, y = 0;
    constexpr Vec2() = default;
    constexpr Vec2(float x_, float y_) : x(x_), y(y_) {}
    Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
    Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
    Vec2 operator*(float s) const { return {x * s, y * s}; }
};

/// 3D vector, point or normal (the role is given by the name of the variable).
struct Vec3 {
    float x = 0, y = 0, z = 0;
    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
    Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
    Vec3 operator-() const { return {-x, -y, -z}; }
    Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
    Vec3 operator/(float s) const { return *this * (1.0f / s); }
    Vec3 operator*(Vec3 o) const { return {x * o.x, y * o.y, z * o.z}; }
    Vec3& operator+=(Vec3 o) { x += o.x; y += o.y; z += o.z; return *this; }
    Vec3& operator-=(Vec3 o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    bool operator==(const Vec3& o) const = default;
};
inline Vec3 operator*(float s, Vec3 v) { return v * s; }

inline float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float absDot(Vec3 a, Vec3 b) { return std::abs(dot(a, b)); }
inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float lengthSquared(Vec3 v) { return dot(v, v); }
inline float length(Vec3 v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalize(Vec3 v) { return v / length(v); }
inline float distance(Vec3 a, Vec3 b) { return length(a - b); }
inline Vec3 min(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3 max(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
/// Flips `v` into the hemisphere of `ref`.
inline Vec3 faceForward(Vec3 v, Vec3 ref) { return dot(v, ref) < 0 ? -v : v; }
inline bool isFinite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Linear RGB radiance, reflectance or throughput.
struct Color {
    float r = 0, g = 0, b = 0;
    constexpr Color() = default;
    constexpr explicit Color(float v) : r(v), g(v), b(v) {}
    constexpr Color(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    Color operator+(Color o) const { return {r + o.r, g + o.g, b + o.b}; }
    Color operator-(Color o) const { return {r - o.r, g - o.g, b - o.b}; }
    Color operator*(Color o) const { return {r * o.r, g * o.g, b * o.b}; }
    Color operator/(Color o) const { return {r / o.r, g / o.g, b / o.b}; }
    Color operator*(float s) const { return {r * s, g * s, b * s}; }
    Color operator/(float s) const { return *this * (1.0f / s); }
    Color& operator+=(Color o) { r += o.r; g += o.g; b += o.b; return *this; }
    Color& operator*=(Color o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    Color& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
    bool operator==(const Color& o) const = default;
    bool isBlack() const { return r == 0 && g == 0 && b == 0; }
    float maxComponent() const { return std::max(r, std::max(g, b)); }
    float average() const { return (r + g + b) * (1.0f / 3.0f); }
    /// Rec. 709 luminance.
    float luminance() const { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
    bool isFinite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
};
inline Color operator*(float s, Color c) { return c * s; }

template <typename T>
inline T clamp(T v, T lo, T hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }
inline float safeSqrt(float v) { return std::sqrt(std::max(0.0f, v)); }
inline float sqr(float v) { return v * v; }

}  // namespace viscache
