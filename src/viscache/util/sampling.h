#pragma once
// Warping of uniform samples in [0,1)^2 to common domains, with their densities (pbrt-v3
// chapter 13). Header-only: these are small and sit in every inner loop.

#include "viscache/util/math.h"

namespace viscache {

/// Uniform direction on the unit sphere.
inline Vec3 sampleUniformSphere(Vec2 u) {
    float z = 1.0f - 2.0f * u.x;
    float r = safeSqrt(1.0f - z * z);
    float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
/// Solid-angle density of sampleUniformSphere.
inline float uniformSpherePdf() { return kInv4Pi; }

/// Uniform direction on the hemisphere z >= 0.
inline Vec3 sampleUniformHemisphere(Vec2 u) {
    float z = u.x;
    float r = safeSqrt(1.0f - z * z);
    float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
/// Solid-angle density of sampleUniformHemisphere.
inline float uniformHemispherePdf() { return kInv2Pi; }

/// Point on the unit disk by Shirley-Chiu's concentric map (low distortion, keeps
/// stratification).
inline Vec2 sampleConcentricDisk(Vec2 u) {
    float ox = 2.0f * u.x - 1.0f, oy = 2.0f * u.y - 1.0f;
    if (ox == 0 && oy == 0) return {0, 0};
    float r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = (kPi / 4) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2 - (kPi / 4) * (ox / oy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}
/// Area density of sampleConcentricDisk on the unit disk.
inline float concentricDiskPdf() { return kInvPi; }

/// Cosine-weighted direction on the hemisphere z >= 0 (Malley's method: a concentric disk
/// point lifted onto the hemisphere).
inline Vec3 sampleCosineHemisphere(Vec2 u) {
    Vec2 d = sampleConcentricDisk(u);
    float z = safeSqrt(1.0f - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
/// Solid-angle density of sampleCosineHemisphere for a direction with cos(theta) = cosTheta.
inline float cosineHemispherePdf(float cosTheta) { return std::max(0.0f, cosTheta) * kInvPi; }

/// Uniform point on a triangle as barycentrics (b0, b1); the third is 1 - b0 - b1.
inline Vec2 sampleUniformTriangle(Vec2 u) {
    float su0 = std::sqrt(u.x);
    return {1.0f - su0, u.y * su0};
}
/// Area density of sampleUniformTriangle on a triangle of area `area`.
inline float uniformTrianglePdf(float area) { return area > 0 ? 1.0f / area : 0.0f; }

/// Uniform direction in the cone around +z with half-angle acos(cosThetaMax).
inline Vec3 sampleUniformCone(Vec2 u, float cosThetaMax) {
    float cosTheta = (1.0f - u.x) + u.x * cosThetaMax;
    float sinTheta = safeSqrt(1.0f - cosTheta * cosTheta);
    float phi = u.y * 2.0f * kPi;
    return {std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta};
}
/// Solid-angle density of sampleUniformCone (inside the cone).
inline float uniformConePdf(float cosThetaMax) {
    return 1.0f / (2.0f * kPi * (1.0f - cosThetaMax));
}

/// Veach's power heuristic (beta = 2): MIS weight of strategy f taken nf times with density
/// fPdf against strategy g taken ng times with density gPdf. Zero when both densities are 0.
inline float powerHeuristic(int nf, float fPdf, int ng, float gPdf) {
    float f = float(nf) * fPdf, g = float(ng) * gPdf;
    if (!(f > 0)) return 0.0f;
    if (std::isinf(f)) return std::isinf(g) ? 0.5f : 1.0f;
    // Ratios instead of squares: f * f overflows for the huge pdfs of near-specular lobes.
    if (f >= g) {
        float r = g / f;
        return 1.0f / (1.0f + r * r);
    }
    float r = f / g;
    return (r * r) / (1.0f + r * r);
}

}  // namespace viscache
