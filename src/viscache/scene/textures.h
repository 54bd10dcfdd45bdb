#pragma once
// pbrt-v3's texture classes as functions of uv: constant, scale, mix, checkerboard and image
// maps (MIP-mapped, EWA or trilinear over the lookup's footprint), with pbrt's 2D uv mapping.

#include <memory>
#include <type_traits>

#include "viscache/scene/mip_map.h"
#include "viscache/scene/texture.h"

namespace viscache {

/// pbrt's UVMapping2D: (s, t) = (uscale u + udelta, vscale v + vdelta).
struct UvMapping {
    float su = 1, sv = 1, du = 0, dv = 0;
    Vec2 map(Vec2 uv) const { return {su * uv.x + du, sv * uv.y + dv}; }
    /// The footprint too: st's derivatives are uv's scaled.
    TexCoord map(const TexCoord& tc) const {
        return {map(tc.uv), Vec2(su * tc.dx.x, sv * tc.dx.y), Vec2(su * tc.dy.x, sv * tc.dy.y)};
    }
};

/// A texture with the same value everywhere; materials query value() to decide, once, whether
/// a lobe is present at all.
template <typename T>
class ConstantTexture final : public Texture<T> {
public:
    explicit ConstantTexture(T value) : m_value(value) {}
    T eval(const TexCoord&) const override { return m_value; }
    const T& value() const { return m_value; }

private:
    T m_value;
};

/// The value of a constant texture, or nullptr if `tex` varies over uv.
template <typename T>
const T* constantValue(const std::shared_ptr<const Texture<T>>& tex) {
    auto* c = dynamic_cast<const ConstantTexture<T>*>(tex.get());
    return c ? &c->value() : nullptr;
}

/// tex1 * tex2.
template <typename T>
class ScaleTexture final : public Texture<T> {
public:
    ScaleTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b)
        : m_a(std::move(a)), m_b(std::move(b)),
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups()})),
          m_filters(anyFiltersFootprint(m_a, m_b)) {}
    T eval(const TexCoord& tc) const override { return m_a->eval(tc) * m_b->eval(tc); }
    uint64_t lookups() const override { return m_lookups; }
    bool filtersFootprint() const override { return m_filters; }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    uint64_t m_lookups;
    bool m_filters;
};

/// (1 - amount) tex1 + amount tex2.
template <typename T>
class MixTexture final : public Texture<T> {
public:
    MixTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b,
               FloatTexturePtr amount)
        : m_a(std::move(a)), m_b(std::move(b)), m_amount(std::move(amount)),
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups(), m_amount->lookups()})),
          m_filters(anyFiltersFootprint(m_a, m_b, m_amount)) {}
    T eval(const TexCoord& tc) const override {
        float t = m_amount->eval(tc);
        return m_a->eval(tc) * (1 - t) + m_b->eval(tc) * t;
    }
    uint64_t lookups() const override { return m_lookups; }
    bool filtersFootprint() const override { return m_filters; }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    FloatTexturePtr m_amount;
    uint64_t m_lookups;
    bool m_filters;
};

/// 2D checkerboard: tex1 where floor(s) + floor(t) is even, tex2 elsewhere (point-sampled:
/// pbrt-v3's closed-form antialiasing needs ray differentials, which the cache does not keep).
template <typename T>
class CheckerboardTexture final : public Texture<T> {
public:
    CheckerboardTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b,
                        UvMapping mapping)
        : m_a(std::move(a)), m_b(std::move(b)), m_mapping(mapping),
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups()})),
          m_filters(anyFiltersFootprint(m_a, m_b)) {}
    uint64_t lookups() const override { return m_lookups; }
    bool filtersFootprint() const override { return m_filters; }
    T eval(const TexCoord& tc) const override {
        Vec2 st = m_mapping.map(tc.uv);
        long sum = long(std::floor(st.x)) + long(std::floor(st.y));
        return (sum & 1) == 0 ? m_a->eval(tc) : m_b->eval(tc);
    }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    UvMapping m_mapping;
    uint64_t m_lookups;
    bool m_filters;
};

/// An image map: scale * image(st) filtered over the footprint, optionally inverted to
/// max(0, 1 - value) (pbrt-v4's "invert", applied after the scale). The float version
/// averages the channels.
template <typename T>
class ImageTexture final : public Texture<T> {
public:
    ImageTexture(std::shared_ptr<const MipMap> mip, UvMapping mapping, WrapMode wrap,
                 MipFilter filter, float scale, bool invert)
        : m_mip(std::move(mip)), m_mapping(mapping), m_wrap(wrap), m_filter(filter),
          m_scale(scale), m_invert(invert) {}
    T eval(const TexCoord& tc) const override {
        const TexCoord st = m_mapping.map(tc);
        Color c = m_mip->lookup(st.uv, st.dx, st.dy, m_wrap, m_filter) * m_scale;
        if (m_invert) c = Color(std::max(0.0f, 1 - c.r), std::max(0.0f, 1 - c.g),
                                std::max(0.0f, 1 - c.b));
        if constexpr (std::is_same_v<T, float>) return c.average();
        else return c;
    }
    bool filtersFootprint() const override { return true; }

private:
    std::shared_ptr<const MipMap> m_mip;
    UvMapping m_mapping;
    WrapMode m_wrap;
    MipFilter m_filter;
    float m_scale;
    bool m_invert;
};

/// A float texture used where a colour is expected (grey).
class GreyTexture final : public ColorTexture {
public:
    explicit GreyTexture(FloatTexturePtr tex) : m_tex(std::move(tex)) {}
    Color eval(const TexCoord& tc) const override { return Color(m_tex->eval(tc)); }
    uint64_t lookups() const override { return compositeLookups({m_tex->lookups()}); }
    bool filtersFootprint() const override { return m_tex->filtersFootprint(); }

private:
    FloatTexturePtr m_tex;
};

/// A colour texture used where a float is expected (channel average).
class AverageTexture final : public FloatTexture {
public:
    explicit AverageTexture(ColorTexturePtr tex) : m_tex(std::move(tex)) {}
    float eval(const TexCoord& tc) const override { return m_tex->eval(tc).average(); }
    uint64_t lookups() const override { return compositeLookups({m_tex->lookups()}); }
    bool filtersFootprint() const override { return m_tex->filtersFootprint(); }

private:
    ColorTexturePtr m_tex;
};

}  // namespace viscache
