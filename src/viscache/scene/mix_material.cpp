#include "viscache/scene/mix_material.h"

namespace viscache {

Color MixMaterial::amount(const TexCoord& uv) const {
    Color a = m_amount->eval(uv);
    return {clamp(a.r, 0.0f, 1.0f), clamp(a.g, 0.0f, 1.0f), clamp(a.b, 0.0f, 1.0f)};
}

Color MixMaterial::eval(const TexCoord& uv, Vec3 wo, Vec3 wi) const {
    Color a = amount(uv);
    return a * m_first->eval(uv, wo, wi) + (Color(1) - a) * m_second->eval(uv, wo, wi);
}

float MixMaterial::pdf(const TexCoord& uv, Vec3 wo, Vec3 wi) const {
    float p = amount(uv).average();
    return p * m_first->pdf(uv, wo, wi) + (1 - p) * m_second->pdf(uv, wo, wi);
}

std::optional<BsdfSample> MixMaterial::sample(const TexCoord& uv, Vec3 wo, float uLobe,
                                              Vec2 u) const {
    Color a = amount(uv);
    float p = a.average();
    bool first = uLobe < p;
    // Rescale uLobe to [0, 1) inside the chosen interval for the material's own lobe choice.
    float uc = first ? uLobe / p : (uLobe - p) / (1 - p);
    uc = clamp(uc, 0.0f, kOneMinusEpsilon);
    std::optional<BsdfSample> s = (first ? m_first : m_second)->sample(uv, wo, uc, u);
    if (!s) return std::nullopt;
    if (s->specular) {
        s->f = s->f * (first ? a : Color(1) - a);
        s->pdf *= first ? p : 1 - p;
        if (!(s->pdf > 0)) return std::nullopt;
        return s;
    }
    s->f = eval(uv, wo, s->wi);
    s->pdf = pdf(uv, wo, s->wi);
    if (!(s->pdf > 0) || s->f.isBlack()) return std::nullopt;
    return s;
}

}  // namespace viscache
