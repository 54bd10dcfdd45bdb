#include "viscache/scene/lobe_material.h"

#include "viscache/scene/microfacet.h"
#include "viscache/scene/textures.h"

namespace viscache {

Color LobeMaterial::eval(const TexCoord& uv, Vec3 wo, Vec3 wi) const {
    LobeMix mix(!isTransmissive());
    addLobes(uv, wo, mix);
    return mix.eval(wo, wi);
}

float LobeMaterial::pdf(const TexCoord& uv, Vec3 wo, Vec3 wi) const {
    LobeMix mix(!isTransmissive());
    addLobes(uv, wo, mix);
    return mix.pdf(wo, wi);
}

std::optional<BsdfSample> LobeMaterial::sample(const TexCoord& uv, Vec3 wo, float uLobe,
                                               Vec2 u) const {
    LobeMix mix(!isTransmissive());
    addLobes(uv, wo, mix);
    return mix.sample(wo, uLobe, u);
}

std::pair<float, float> Roughness::alphas(const TexCoord& uv) const {
    float au = std::max(0.0f, u->eval(uv)), av = std::max(0.0f, v->eval(uv));
    if (zeroIsSmooth && au == 0 && av == 0) return {0.0f, 0.0f};
    if (remap) {
        au = TrowbridgeReitz::roughnessToAlpha(au);
        av = TrowbridgeReitz::roughnessToAlpha(av);
    }
    return {au, av};
}

bool Roughness::smoothEverywhere() const {
    const float* cu = constantValue(u);
    const float* cv = constantValue(v);
    if (!cu || !cv) return false;
    auto [au, av] = alphas(Vec2());
    return TrowbridgeReitz::effectivelySmooth(au, av);
}

}  // namespace viscache
