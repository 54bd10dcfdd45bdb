#pragma once
// Direction geometry in the local shading frame (z = shading normal) shared by the BSDF lobes:
// reflection and refraction. Cosine-weighted sampling is util/sampling.h's.

#include <optional>

#include "viscache/util/math.h"

namespace viscache {

/// |cos| of the angle between `w` and the shading normal.
inline float absCosTheta(Vec3 w) { return std::abs(w.z); }
/// True if both directions lie strictly on the same side of the surface.
inline bool sameHemisphere(Vec3 a, Vec3 b) { return a.z * b.z > 0; }

/// Mirror image of `wo` about the unit normal `n` (both point away from the surface).
inline Vec3 reflect(Vec3 wo, Vec3 n) { return -wo + n * (2 * dot(wo, n)); }

/// Refracted direction and the relative index of refraction actually crossed.
struct Refraction {
    Vec3 wt;     ///< transmitted direction (unit, on the other side of `n` than wo)
    float etap;  ///< eta if wo is on n's side (entering), 1/eta otherwise
};

/// Refracts `wo` through an interface with unit normal `n` whose inside (the -n side) has
/// relative index of refraction `eta`; nullopt on total internal reflection (pbrt-v4's Refract).
inline std::optional<Refraction> refract(Vec3 wo, Vec3 n, float eta) {
    float cosI = dot(n, wo);
    if (cosI < 0) {  // leaving the medium: the interface is seen from inside
        eta = 1 / eta;
        cosI = -cosI;
        n = -n;
    }
    float sin2I = std::max(0.0f, 1 - cosI * cosI);
    float sin2T = sin2I / (eta * eta);
    if (sin2T >= 1) return std::nullopt;
    float cosT = safeSqrt(1 - sin2T);
    return Refraction{-wo / eta + n * (cosI / eta - cosT), eta};
}

}  // namespace viscache
