#pragma once
// pbrt-v3's "mix" material: amount * first + (1 - amount) * second, per colour channel.

#include <algorithm>
#include <memory>

#include "viscache/scene/material.h"
#include "viscache/scene/texture.h"

namespace viscache {

/// Blend of two materials; sampling picks one with probability average(amount) and the
/// result (f, pdf) is that of the whole blend, so eval, pdf and sample stay consistent.
class MixMaterial final : public Material {
public:
    MixMaterial(std::shared_ptr<const Material> first, std::shared_ptr<const Material> second,
                ColorTexturePtr amount)
        : Material(first->filtersFootprint() || second->filtersFootprint() ||
                   anyFiltersFootprint(amount)),
          m_first(std::move(first)),
          m_second(std::move(second)),
          m_amount(std::move(amount)),
          m_nested(std::min(1 + m_first->nestedMaterials() + m_second->nestedMaterials(),
                            kMaxNestedMaterials + 1)) {}
    Color eval(const TexCoord& uv, Vec3 wo, Vec3 wi) const override;
    float pdf(const TexCoord& uv, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const TexCoord& uv, Vec3 wo, float uLobe,
                                     Vec2 u) const override;
    bool hasSmoothLobes() const override {
        return m_first->hasSmoothLobes() || m_second->hasSmoothLobes();
    }
    bool isTransmissive() const override {
        return m_first->isTransmissive() || m_second->isTransmissive();
    }
    std::string typeName() const override { return "mix"; }
    uint64_t nestedMaterials() const override { return m_nested; }

private:
    /// Clamped amount at uv (the first material's colour weight).
    Color amount(const TexCoord& uv) const;

    std::shared_ptr<const Material> m_first, m_second;
    ColorTexturePtr m_amount;
    uint64_t m_nested;
};

}  // namespace viscache
