#pragma once
// Materials are BSDFs evaluated in the local shading frame (z = shading normal). They depend
// on uv only (textures), so the visibility cache can shade a vertex from its texel payload.

#include <cstdint>
#include <optional>
#include <string>

#include "viscache/scene/tex_coord.h"
#include "viscache/util/math.h"

namespace viscache {

class LobeMix;

/// One BSDF sample. `f` is the BSDF value (without the cosine); throughput is updated with
/// f * |cos(wi)| / pdf. For delta lobes `specular` is true, pdf is the discrete probability of
/// choosing that lobe, and f holds the delta's weight divided by |cos(wi)|.
struct BsdfSample {
    Vec3 wi;        ///< sampled incident direction, local frame
    Color f;        ///< BSDF value
    float pdf = 0;  ///< solid-angle pdf (or lobe probability for delta lobes)
    bool specular = false;
    /// Relative index of refraction crossed (1 for reflection), for Russian roulette.
    float eta = 1.0f;
};

/// A surface's scattering. Directions are in the local shading frame; both wo and wi point
/// away from the surface. All methods are thread-safe (const, no caches).
class Material {
public:
    virtual ~Material() = default;
    /// BSDF value f(wo, wi) without the cosine; zero for delta lobes.
    virtual Color eval(const TexCoord& uv, Vec3 wo, Vec3 wi) const = 0;
    /// Solid-angle pdf with which `sample` returns wi (non-delta part only).
    virtual float pdf(const TexCoord& uv, Vec3 wo, Vec3 wi) const = 0;
    /// Samples wi; `uLobe` chooses among lobes, `u` drives the lobe's warp.
    virtual std::optional<BsdfSample> sample(const TexCoord& uv, Vec3 wo, float uLobe,
                                             Vec2 u) const = 0;
    /// True if the BSDF has a non-delta part (next-event estimation is worthwhile).
    virtual bool hasSmoothLobes() const = 0;
    /// True if the BSDF at `uv` is exactly Lambertian, f = albedo / pi, with `albedo` set:
    /// instant radiosity then shades many VPLs without evaluating the BSDF per pair.
    virtual bool lambertian(const TexCoord& uv, Color* albedo) const {
        (void)uv;
        (void)albedo;
        return false;
    }
    /// Builds the BSDF at (uv, wo) into `mix`, constructed with opaque = !isTransmissive(), so
    /// that mix->eval(wo, wi) is eval(uv, wo, wi) without evaluating textures for every wi
    /// (instant radiosity evaluates a pixel's BSDF for every VPL). False if the material is
    /// not made of lobes: then call eval.
    virtual bool lobes(const TexCoord& uv, Vec3 wo, LobeMix* mix) const {
        (void)uv;
        (void)wo;
        (void)mix;
        return false;
    }
    /// True if it transmits light (the shading normal must then not flip wo into the
    /// upper hemisphere).
    virtual bool isTransmissive() const { return false; }
    /// Short type name for messages ("matte", "metal", ...).
    virtual std::string typeName() const = 0;
    /// Materials one eval() visits, this one included (a mix adds both of its own).
    virtual uint64_t nestedMaterials() const { return 1; }
    /// True if one of its textures filters an image over the uv footprint: only then is the
    /// footprint (ray differentials) worth computing at a hit.
    bool filtersFootprint() const { return m_filtersFootprint; }

protected:
    /// `filtersFootprint`: from the material's textures (and nested materials), which every
    /// material must say.
    explicit Material(bool filtersFootprint) : m_filtersFootprint(filtersFootprint) {}

private:
    bool m_filtersFootprint;
};

/// Mix materials whose eval() would visit more materials than this are refused when built:
/// the recursion of a long chain of mixes, and the doubling of one whose links mix the same
/// material twice, are bounded by it.
inline constexpr uint64_t kMaxNestedMaterials = 1024;

}  // namespace viscache
