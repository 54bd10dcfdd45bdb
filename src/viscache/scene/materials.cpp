#include "viscache/scene/materials.h"

#include "viscache/scene/dielectric_bxdf.h"
#include "viscache/scene/diffuse_bxdf.h"
#include "viscache/scene/fresnel_blend_bxdf.h"
#include "viscache/scene/microfacet_bxdf.h"
#include "viscache/scene/specular_bxdf.h"
#include "viscache/scene/textures.h"

namespace viscache {

namespace {
/// Index of refraction of plastic's coat (pbrt-v3 plastic.cpp).
constexpr float kPlasticEta = 1.5f;

/// Selection weight of a dielectric coat of reflectance scale `ks`: its albedo is about
/// ks F(wo), but a floor keeps glossy highlights sampled at normal incidence, where F is
/// only 4% yet the lobe is peaked (a heuristic: only variance depends on it).
float coatWeight(Color ks, Vec3 wo, float eta) {
    return ks.average() * (0.25f + 0.75f * frDielectric(std::abs(wo.z), eta));
}

/// Adds a GGX reflection lobe, or its mirror limit for alphas below kSmoothAlpha.
void addGlossy(LobeMix& mix, float weight, Color r, std::pair<float, float> alphas,
               const Fresnel& fresnel) {
    if (TrowbridgeReitz::effectivelySmooth(alphas.first, alphas.second))
        mix.add<SpecularReflectionBxdf>(weight, r, fresnel);
    else
        mix.add<MicrofacetReflectionBxdf>(weight, r,
                                          TrowbridgeReitz(alphas.first, alphas.second), fresnel);
}
}  // namespace

bool MatteMaterial::lambertian(const TexCoord& uv, Color* albedo) const {
    if (clamp(m_sigma->eval(uv), 0.0f, 90.0f) > 0) return false;
    *albedo = clampZero(m_kd->eval(uv));
    return true;
}

void MatteMaterial::addLobes(const TexCoord& uv, Vec3, LobeMix& mix) const {
    Color kd = clampZero(m_kd->eval(uv));
    float sigma = clamp(m_sigma->eval(uv), 0.0f, 90.0f);
    if (sigma > 0)
        mix.add<OrenNayarBxdf>(kd.average(), kd, sigma);
    else
        mix.add<LambertBxdf>(kd.average(), kd);
}

void PlasticMaterial::addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const {
    Color kd = clampZero(m_kd->eval(uv));
    Color ks = clampZero(m_ks->eval(uv));
    mix.add<LambertBxdf>(kd.average(), kd);
    addGlossy(mix, coatWeight(ks, wo, kPlasticEta), ks, m_roughness.alphas(uv),
              Fresnel::dielectric(kPlasticEta));
}

void SubstrateMaterial::addLobes(const TexCoord& uv, Vec3, LobeMix& mix) const {
    Color kd = clampZero(m_kd->eval(uv));
    Color ks = clampZero(m_ks->eval(uv));
    auto [ax, ay] = m_roughness.alphas(uv);
    // FresnelBlend has no delta limit; kMinAlpha keeps its peak finite.
    if (!kd.isBlack() || !ks.isBlack())
        mix.add<FresnelBlendBxdf>(1.0f, kd, ks, TrowbridgeReitz(ax, ay));
}

void MetalMaterial::addLobes(const TexCoord& uv, Vec3, LobeMix& mix) const {
    Fresnel fresnel = Fresnel::conductor(clampZero(m_eta->eval(uv)), clampZero(m_k->eval(uv)));
    addGlossy(mix, 1.0f, Color(1), m_roughness.alphas(uv), fresnel);
}

void MirrorMaterial::addLobes(const TexCoord& uv, Vec3, LobeMix& mix) const {
    Color kr = clampZero(m_kr->eval(uv));
    mix.add<SpecularReflectionBxdf>(kr.average(), kr, Fresnel::none());
}

void GlassMaterial::addLobes(const TexCoord& uv, Vec3, LobeMix& mix) const {
    Color kr = clampZero(m_kr->eval(uv)), kt = clampZero(m_kt->eval(uv));
    float eta = m_eta->eval(uv);
    if (!(eta > 0)) eta = 1.5f;
    auto [ax, ay] = m_roughness.alphas(uv);
    bool smooth = TrowbridgeReitz::effectivelySmooth(ax, ay);
    mix.add<DielectricBxdf>(1.0f, kr, kt, eta, TrowbridgeReitz(ax, ay), smooth);
}

UberMaterial::UberMaterial(UberParams params)
    : LobeMaterial(anyFiltersFootprint(params.kd, params.ks, params.kr, params.kt, params.opacity,
                                       params.eta) ||
                   params.roughness.filtersFootprint()),
      m_p(std::move(params)) {
    const Color* opacity = constantValue(m_p.opacity);
    const Color* kt = constantValue(m_p.kt);
    bool opaque = opacity && opacity->r >= 1 && opacity->g >= 1 && opacity->b >= 1;
    m_transmissive = !opaque || !(kt && kt->isBlack());
    const Color* kd = constantValue(m_p.kd);
    const Color* ks = constantValue(m_p.ks);
    m_hasSmooth = !(kd && kd->isBlack() && ks && ks->isBlack());
}

bool UberMaterial::lambertian(const TexCoord& uv, Color* albedo) const {
    Color op = m_p.opacity->eval(uv);
    op = Color(clamp(op.r, 0.0f, 1.0f), clamp(op.g, 0.0f, 1.0f), clamp(op.b, 0.0f, 1.0f));
    if (!(op * clampZero(m_p.ks->eval(uv))).isBlack()) return false;
    *albedo = op * clampZero(m_p.kd->eval(uv));
    return true;
}

void UberMaterial::addLobes(const TexCoord& uv, Vec3 wo, LobeMix& mix) const {
    Color op = m_p.opacity->eval(uv);
    op = Color(clamp(op.r, 0.0f, 1.0f), clamp(op.g, 0.0f, 1.0f), clamp(op.b, 0.0f, 1.0f));
    Color t = Color(1) - op;
    float eta = m_p.eta->eval(uv);
    if (!(eta > 0)) eta = 1.5f;
    mix.add<PassThroughBxdf>(t.average(), t);
    Color kd = op * clampZero(m_p.kd->eval(uv));
    mix.add<LambertBxdf>(kd.average(), kd);
    Color ks = op * clampZero(m_p.ks->eval(uv));
    if (!ks.isBlack())
        addGlossy(mix, coatWeight(ks, wo, eta), ks, m_p.roughness.alphas(uv),
                  Fresnel::dielectric(eta));
    Color kr = op * clampZero(m_p.kr->eval(uv));
    mix.add<SpecularReflectionBxdf>(kr.average(), kr, Fresnel::dielectric(eta));
    Color kt = op * clampZero(m_p.kt->eval(uv));
    mix.add<SpecularTransmissionBxdf>(kt.average(), kt, eta);
}

}  // namespace viscache
