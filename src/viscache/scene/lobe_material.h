#pragma once
// Base of the pbrt-v3 materials: a material evaluates its textures at uv, builds a LobeMix and
// delegates eval/pdf/sample to it, so the three always describe the same BSDF.

#include "viscache/scene/lobe_mix.h"
#include "viscache/scene/material.h"
#include "viscache/scene/texture.h"

namespace viscache {

/// A Material made of lobes; subclasses only say which lobes exist at uv.
class LobeMaterial : public Material {
public:
    explicit LobeMaterial(bool filtersFootprint) : Material(filtersFootprint) {}
    Color eval(const TexCoord& uv, Vec3 wo, Vec3 wi) const final;
    float pdf(const TexCoord& uv, Vec3 wo, Vec3 wi) const final;
    std::optional<BsdfSample> sample(const TexCoord& uv, Vec3 wo, float uLobe, Vec2 u) const final;
    bool lobes(const TexCoord& uv, Vec3 wo, LobeMix* mix) const final {
        addLobes(uv, wo, *mix);
        return true;
    }

protected:
    /// Adds the lobes at `uv` to `mix`. Selection weights may depend on wo (never on wi).
    virtual void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const = 0;
};

/// Texture values are clamped to be non-negative, as pbrt-v3 does for reflectances.
inline Color clampZero(Color c) {
    return {std::max(0.0f, c.r), std::max(0.0f, c.g), std::max(0.0f, c.b)};
}

/// The roughness parameters of a microfacet lobe and their conversion to GGX alphas.
struct Roughness {
    FloatTexturePtr u, v;  ///< "uroughness"/"vroughness" (or both "roughness")
    bool remap = true;     ///< "remaproughness": pbrt-v3's RoughnessToAlpha
    /// pbrt-v3 glass: roughness exactly 0 means smooth before any remapping (the remap
    /// would otherwise turn 0 into alpha 0.047).
    bool zeroIsSmooth = false;

    /// (alpha_x, alpha_y) at uv.
    std::pair<float, float> alphas(const TexCoord& uv) const;
    /// True if the roughness is constant and below TrowbridgeReitz::kSmoothAlpha: the lobe is
    /// then a delta everywhere.
    bool smoothEverywhere() const;
    /// True if a roughness texture filters over the footprint.
    bool filtersFootprint() const { return anyFiltersFootprint(u, v); }
};

}  // namespace viscache
