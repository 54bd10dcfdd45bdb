#pragma once
// pbrt-v3's materials as combinations of lobes (pbrt-v3 src/materials/*.cpp semantics; the
// factory in material_factory.cpp reads their parameters and defaults).

#include "viscache/scene/lobe_material.h"

namespace viscache {

/// "matte": Lambertian Kd, or Oren-Nayar when sigma (degrees) > 0.
class MatteMaterial final : public LobeMaterial {
public:
    MatteMaterial(ColorTexturePtr kd, FloatTexturePtr sigma)
        : LobeMaterial(anyFiltersFootprint(kd, sigma)), m_kd(std::move(kd)),
          m_sigma(std::move(sigma)) {}
    bool hasSmoothLobes() const override { return true; }
    /// Lambertian where sigma is 0 (Oren-Nayar otherwise).
    bool lambertian(const TexCoord& uv, Color* albedo) const override;
    std::string typeName() const override { return "matte"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_kd;
    FloatTexturePtr m_sigma;
};

/// "plastic": Lambertian Kd plus a GGX coat Ks with dielectric Fresnel (eta 1.5). The two are
/// added without energy coupling, as in pbrt-v3, so Kd + Ks <= 1 keeps the albedo below 1.
class PlasticMaterial final : public LobeMaterial {
public:
    PlasticMaterial(ColorTexturePtr kd, ColorTexturePtr ks, Roughness roughness)
        : LobeMaterial(anyFiltersFootprint(kd, ks) || roughness.filtersFootprint()),
          m_kd(std::move(kd)), m_ks(std::move(ks)), m_roughness(std::move(roughness)) {}
    bool hasSmoothLobes() const override { return true; }
    std::string typeName() const override { return "plastic"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_kd, m_ks;
    Roughness m_roughness;
};

/// "substrate": pbrt-v3's FresnelBlend (Ashikhmin-Shirley) with a GGX distribution.
class SubstrateMaterial final : public LobeMaterial {
public:
    SubstrateMaterial(ColorTexturePtr kd, ColorTexturePtr ks, Roughness roughness)
        : LobeMaterial(anyFiltersFootprint(kd, ks) || roughness.filtersFootprint()),
          m_kd(std::move(kd)), m_ks(std::move(ks)), m_roughness(std::move(roughness)) {}
    bool hasSmoothLobes() const override { return true; }
    std::string typeName() const override { return "substrate"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_kd, m_ks;
    Roughness m_roughness;
};

/// "metal": GGX reflection with conductor Fresnel (eta + i k per channel); a mirror with
/// that Fresnel where alpha < TrowbridgeReitz::kSmoothAlpha.
class MetalMaterial final : public LobeMaterial {
public:
    MetalMaterial(ColorTexturePtr eta, ColorTexturePtr k, Roughness roughness)
        : LobeMaterial(anyFiltersFootprint(eta, k) || roughness.filtersFootprint()),
          m_eta(std::move(eta)), m_k(std::move(k)), m_roughness(std::move(roughness)) {}
    bool hasSmoothLobes() const override { return !m_roughness.smoothEverywhere(); }
    std::string typeName() const override { return "metal"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_eta, m_k;
    Roughness m_roughness;
};

/// "mirror": perfect specular reflection Kr, no Fresnel.
class MirrorMaterial final : public LobeMaterial {
public:
    explicit MirrorMaterial(ColorTexturePtr kr)
        : LobeMaterial(anyFiltersFootprint(kr)), m_kr(std::move(kr)) {}
    bool hasSmoothLobes() const override { return false; }
    std::string typeName() const override { return "mirror"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_kr;
};

/// "glass": a dielectric interface of index eta with reflection Kr and transmission Kt;
/// smooth (deltas) unless the roughness gives alpha >= TrowbridgeReitz::kSmoothAlpha.
class GlassMaterial final : public LobeMaterial {
public:
    GlassMaterial(ColorTexturePtr kr, ColorTexturePtr kt, FloatTexturePtr eta, Roughness roughness)
        : LobeMaterial(anyFiltersFootprint(kr, kt, eta) || roughness.filtersFootprint()),
          m_kr(std::move(kr)), m_kt(std::move(kt)), m_eta(std::move(eta)),
          m_roughness(std::move(roughness)) {}
    bool hasSmoothLobes() const override { return !m_roughness.smoothEverywhere(); }
    bool isTransmissive() const override { return true; }
    std::string typeName() const override { return "glass"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    ColorTexturePtr m_kr, m_kt;
    FloatTexturePtr m_eta;
    Roughness m_roughness;
};

/// The parameters of an uber material (pbrt-v3 defaults are set by the factory).
struct UberParams {
    ColorTexturePtr kd, ks, kr, kt, opacity;
    FloatTexturePtr eta;
    Roughness roughness;
};

/// "uber": opacity-scaled Lambertian Kd, GGX coat Ks, mirror Kr and smooth refraction Kt
/// (dielectric Fresnel of index eta), plus a pass-through lobe of weight 1 - opacity
/// (pbrt-v3). With any transmission it is two-sided: hit from behind it reflects alike.
class UberMaterial final : public LobeMaterial {
public:
    explicit UberMaterial(UberParams params);
    bool hasSmoothLobes() const override { return m_hasSmooth; }
    bool isTransmissive() const override { return m_transmissive; }
    /// Lambertian (opacity * Kd; the other lobes are deltas) where Ks is black.
    bool lambertian(const TexCoord& uv, Color* albedo) const override;
    std::string typeName() const override { return "uber"; }

protected:
    void addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const override;

private:
    UberParams m_p;
    bool m_transmissive;
    bool m_hasSmooth;
};

}  // namespace viscache
