#pragma once
// Fresnel reflectance of dielectric and conductor interfaces (pbrt-v3/v4 formulas).

#include "viscache/util/math.h"

namespace viscache {

/// Unpolarised Fresnel reflectance of a dielectric interface with relative index of refraction
/// `eta` (inside over outside); `cosI` < 0 means the light arrives from inside. Returns 1 on
/// total internal reflection.
inline float frDielectric(float cosI, float eta) {
    cosI = clamp(cosI, -1.0f, 1.0f);
    if (cosI < 0) {
        eta = 1 / eta;
        cosI = -cosI;
    }
    float sin2T = (1 - cosI * cosI) / (eta * eta);
    if (sin2T >= 1) return 1;
    float cosT = safeSqrt(1 - sin2T);
    float rParallel = (eta * cosI - cosT) / (eta * cosI + cosT);
    float rPerpendicular = (cosI - eta * cosT) / (cosI + eta * cosT);
    return (rParallel * rParallel + rPerpendicular * rPerpendicular) / 2;
}

/// Fresnel reflectance of a conductor with complex index eta + i k per RGB channel, seen from
/// a dielectric of index 1 (pbrt-v3's FrConductor; `cosI` is taken by absolute value).
inline Color frConductor(float cosI, Color eta, Color k) {
    cosI = std::min(std::abs(cosI), 1.0f);
    float cos2 = cosI * cosI, sin2 = 1 - cos2;
    Color out;
    for (int c = 0; c < 3; ++c) {
        float eta2 = eta[c] * eta[c], k2 = k[c] * k[c];
        float t0 = eta2 - k2 - sin2;
        float a2PlusB2 = std::sqrt(std::max(0.0f, t0 * t0 + 4 * eta2 * k2));
        float t1 = a2PlusB2 + cos2;
        float a = safeSqrt(0.5f * (a2PlusB2 + t0));
        float t2 = 2 * cosI * a;
        float rs = (t1 - t2) / (t1 + t2);
        float t3 = cos2 * a2PlusB2 + sin2 * sin2;
        float t4 = t2 * sin2;
        float rp = rs * (t3 - t4) / (t3 + t4);
        out[c] = clamp(0.5f * (rp + rs), 0.0f, 1.0f);
    }
    return out;
}

/// Schlick's weight (1 - cos)^5, clamped for |cos| slightly above 1.
inline float schlickWeight(float cosI) {
    float m = clamp(1 - cosI, 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

/// The Fresnel term of a reflection lobe: none (always 1), dielectric or conductor.
struct Fresnel {
    enum class Kind { None, Dielectric, Conductor };
    Kind kind = Kind::None;
    float eta = 1;  ///< dielectric relative index of refraction
    Color etaC;     ///< conductor: real part of the index per channel
    Color k;        ///< conductor: absorption coefficient per channel

    static Fresnel none() { return {}; }
    static Fresnel dielectric(float eta) { return {Kind::Dielectric, eta, {}, {}}; }
    static Fresnel conductor(Color eta, Color k) { return {Kind::Conductor, 1, eta, k}; }

    /// Reflectance for the cosine between the incident direction and the (micro)normal.
    Color eval(float cosI) const {
        switch (kind) {
            case Kind::Dielectric: return Color(frDielectric(cosI, eta));
            case Kind::Conductor: return frConductor(cosI, etaC, k);
            default: return Color(1);
        }
    }
};

}  // namespace viscache
