#pragma once
// pbrt-v3's texture classes as functions of uv: constant, scale, mix, checkerboard and image
// maps (bilinear), with pbrt's 2D uv mapping.

#include <memory>
#include <type_traits>

#include "viscache/scene/image.h"
#include "viscache/scene/texture.h"

namespace viscache {

/// pbrt's UVMapping2D: (s, t) = (uscale u + udelta, vscale v + vdelta).
struct UvMapping {
    float su = 1, sv = 1, du = 0, dv = 0;
    Vec2 map(Vec2 uv) const { return {su * uv.x + du, sv * uv.y + dv}; }
};

/// A texture with the same value everywhere; materials query value() to decide, once, whether
/// a lobe is present at all.
template <typename T>
class ConstantTexture final : public Texture<T> {
public:
    explicit ConstantTexture(T value) : m_value(value) {}
    T eval(Vec2) const override { return m_value; }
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
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups()})) {}
    T eval(Vec2 uv) const override { return m_a->eval(uv) * m_b->eval(uv); }
    uint64_t lookups() const override { return m_lookups; }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    uint64_t m_lookups;
};

/// (1 - amount) tex1 + amount tex2.
template <typename T>
class MixTexture final : public Texture<T> {
public:
    MixTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b,
               FloatTexturePtr amount)
        : m_a(std::move(a)), m_b(std::move(b)), m_amount(std::move(amount)),
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups(), m_amount->lookups()})) {}
    T eval(Vec2 uv) const override {
        float t = m_amount->eval(uv);
        return m_a->eval(uv) * (1 - t) + m_b->eval(uv) * t;
    }
    uint64_t lookups() const override { return m_lookups; }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    FloatTexturePtr m_amount;
    uint64_t m_lookups;
};

/// 2D checkerboard: tex1 where floor(s) + floor(t) is even, tex2 elsewhere (point-sampled:
/// pbrt-v3's closed-form antialiasing needs ray differentials, which the cache does not keep).
template <typename T>
class CheckerboardTexture final : public Texture<T> {
public:
    CheckerboardTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b,
                        UvMapping mapping)
        : m_a(std::move(a)), m_b(std::move(b)), m_mapping(mapping),
          m_lookups(compositeLookups({m_a->lookups(), m_b->lookups()})) {}
    uint64_t lookups() const override { return m_lookups; }
    T eval(Vec2 uv) const override {
        Vec2 st = m_mapping.map(uv);
        long sum = long(std::floor(st.x)) + long(std::floor(st.y));
        return (sum & 1) == 0 ? m_a->eval(uv) : m_b->eval(uv);
    }

private:
    std::shared_ptr<const Texture<T>> m_a, m_b;
    UvMapping m_mapping;
    uint64_t m_lookups;
};

/// How image lookups outside [0, 1] behave.
enum class WrapMode { Repeat, Clamp, Black };

/// Bilinear lookup of `image` at texture coordinates st, v = 0 being the bottom row (pbrt
/// flips images on load; our Image keeps row 0 at the top): pixel centres sit at
/// x = s W - 0.5, y = (1 - t) H - 0.5.
Color bilinearLookup(const Image& image, Vec2 st, WrapMode wrap);

/// An image map: scale * image(st), optionally inverted to max(0, 1 - value) (pbrt-v4's
/// "invert", applied after the scale). The float version averages the channels.
template <typename T>
class ImageTexture final : public Texture<T> {
public:
    ImageTexture(std::shared_ptr<const Image> image, UvMapping mapping, WrapMode wrap,
                 float scale, bool invert)
        : m_image(std::move(image)), m_mapping(mapping), m_wrap(wrap), m_scale(scale),
          m_invert(invert) {}
    T eval(Vec2 uv) const override {
        Color c = bilinearLookup(*m_image, m_mapping.map(uv), m_wrap) * m_scale;
        if (m_invert) c = Color(std::max(0.0f, 1 - c.r), std::max(0.0f, 1 - c.g),
                                std::max(0.0f, 1 - c.b));
        if constexpr (std::is_same_v<T, float>) return c.average();
        else return c;
    }

private:
    std::shared_ptr<const Image> m_image;
    UvMapping m_mapping;
    WrapMode m_wrap;
    float m_scale;
    bool m_invert;
};

/// A float texture used where a colour is expected (grey).
class GreyTexture final : public ColorTexture {
public:
    explicit GreyTexture(FloatTexturePtr tex) : m_tex(std::move(tex)) {}
    Color eval(Vec2 uv) const override { return Color(m_tex->eval(uv)); }
    uint64_t lookups() const override { return compositeLookups({m_tex->lookups()}); }

private:
    FloatTexturePtr m_tex;
};

/// A colour texture used where a float is expected (channel average).
class AverageTexture final : public FloatTexture {
public:
    explicit AverageTexture(ColorTexturePtr tex) : m_tex(std::move(tex)) {}
    float eval(Vec2 uv) const override { return m_tex->eval(uv).average(); }
    uint64_t lookups() const override { return compositeLookups({m_tex->lookups()}); }

private:
    ColorTexturePtr m_tex;
};

}  // namespace viscache
