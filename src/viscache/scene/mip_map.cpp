#include "viscache/scene/mip_map.h"

#include <array>
#include <cmath>

#include "viscache/util/memory.h"
#include "viscache/util/weak_cache.h"

namespace viscache {

namespace {

/// Texel (x, y) under the wrap mode; nullptr for Black outside the image.
const Color* texel(const Image& image, int x, int y, WrapMode wrap) {
    if (wrap == WrapMode::Repeat) {
        x %= image.width;
        y %= image.height;
        if (x < 0) x += image.width;
        if (y < 0) y += image.height;
    } else if (wrap == WrapMode::Clamp) {
        x = clamp(x, 0, image.width - 1);
        y = clamp(y, 0, image.height - 1);
    } else if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
        return nullptr;
    }
    return &image.at(x, y);
}

/// Output texel i of `to` covers [i, i + 1) * from / to of the source: the source texels it
/// overlaps, each weighted by the overlap (the weights of one output texel sum to 1).
struct Tap {
    int source;
    float weight;
};
std::vector<std::vector<Tap>> areaTaps(int from, int to) {
    std::vector<std::vector<Tap>> taps(static_cast<size_t>(to));
    const double scale = double(from) / double(to);
    for (int i = 0; i < to; ++i) {
        const double a = i * scale, b = (i + 1) * scale;
        for (int s = int(std::floor(a)); s < int(std::ceil(b)) && s < from; ++s) {
            const double overlap = std::min(b, double(s + 1)) - std::max(a, double(s));
            if (overlap > 0) taps[size_t(i)].push_back({s, float(overlap / scale)});
        }
    }
    return taps;
}

/// `image` resampled to w x h by area averaging, rows first, then columns.
Image downsample(const Image& image, int w, int h) {
    const auto tx = areaTaps(image.width, w), ty = areaTaps(image.height, h);
    Image rows;
    rows.width = w;
    rows.height = image.height;
    rows.pixels.resize(size_t(w) * image.height);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < w; ++x) {
            Color c;
            for (const Tap& t : tx[size_t(x)]) c += image.at(t.source, y) * t.weight;
            rows.at(x, y) = c;
        }
    Image out;
    out.width = w;
    out.height = h;
    out.pixels.resize(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Color c;
            for (const Tap& t : ty[size_t(y)]) c += rows.at(x, t.source) * t.weight;
            out.at(x, y) = c;
        }
    return out;
}

/// The EWA weight exp(-alpha r^2) - exp(-alpha) of pbrt-v3 (alpha = 2) tabulated over r^2 in
/// [0, 1): an exp per texel would dominate the lookup.
constexpr int kWeightTableSize = 128;
const std::array<float, kWeightTableSize>& ewaWeights() {
    static const std::array<float, kWeightTableSize> table = [] {
        std::array<float, kWeightTableSize> t{};
        constexpr float kAlpha = 2.0f;
        for (int i = 0; i < kWeightTableSize; ++i) {
            const float r2 = float(i) / float(kWeightTableSize - 1);
            t[size_t(i)] = std::exp(-kAlpha * r2) - std::exp(-kAlpha);
        }
        return t;
    }();
    return table;
}

float lengthSquared2(Vec2 v) { return v.x * v.x + v.y * v.y; }

}  // namespace

Color bilinearLookup(const Image& image, Vec2 st, WrapMode wrap) {
    if (image.width <= 0 || image.height <= 0) return {};
    float x = st.x * image.width - 0.5f;
    float y = (1 - st.y) * image.height - 0.5f;
    if (!std::isfinite(x) || !std::isfinite(y)) return {};
    float fx = std::floor(x), fy = std::floor(y);
    // Reduce far-away coordinates first so the int conversion cannot overflow (fmod is
    // exact, where subtracting a multiple loses the low bits of a large value).
    if (wrap == WrapMode::Repeat) {
        fx = std::fmod(fx, float(image.width));
        fy = std::fmod(fy, float(image.height));
        if (fx < 0) fx += float(image.width);
        if (fy < 0) fy += float(image.height);
    } else {
        fx = clamp(fx, -2.0f, float(image.width) + 1);
        fy = clamp(fy, -2.0f, float(image.height) + 1);
    }
    float dx = x - std::floor(x), dy = y - std::floor(y);
    int x0 = int(fx), y0 = int(fy);
    Color out;
    const float wx[2] = {1 - dx, dx}, wy[2] = {1 - dy, dy};
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
            if (const Color* c = texel(image, x0 + i, y0 + j, wrap)) out += *c * (wx[i] * wy[j]);
    return out;
}

MipMap::MipMap(std::shared_ptr<const Image> image) : m_base(std::move(image)) {
    // The sizes of the levels above the first, each half the one before (at least 1).
    std::vector<std::pair<int, int>> sizes;
    for (int w = m_base->width, h = m_base->height; w > 1 || h > 1;) {
        w = std::max(1, w / 2);
        h = std::max(1, h / 2);
        sizes.emplace_back(w, h);
    }
    // Their texels (a third of the image for square ones, as much again for a strip) and the
    // half-resampled rows each level is built through.
    double texels = 0, rows = 0;
    int previousHeight = m_base->height;
    for (const auto& [w, h] : sizes) {
        texels += double(w) * h;
        rows = std::max(rows, double(w) * previousHeight);
        previousHeight = h;
    }
    requireMemory((texels + rows) * sizeof(Color), "the MIP levels of an image of " +
                                                       std::to_string(m_base->width) + "x" +
                                                       std::to_string(m_base->height) + " pixels");
    m_levels.emplace_back();
    for (const auto& [w, h] : sizes) m_levels.push_back(downsample(level(levels() - 1), w, h));
}

Color MipMap::trilinear(Vec2 st, float width, WrapMode wrap) const {
    const float finest = float(std::max(m_base->width, m_base->height));
    const float lod = std::log2(std::max(width * finest, 1e-8f));
    if (!(lod > 0.0f)) return bilinearLookup(*m_base, st, wrap);
    if (lod >= float(levels() - 1)) return bilinearLookup(level(levels() - 1), st, wrap);
    const int i = int(lod);
    const float f = lod - float(i);
    return bilinearLookup(level(i), st, wrap) * (1 - f) +
           bilinearLookup(level(i + 1), st, wrap) * f;
}

Color MipMap::ewa(int i, Vec2 st, Vec2 axis0, Vec2 axis1, WrapMode wrap) const {
    if (i >= levels() - 1) return bilinearLookup(level(levels() - 1), st, wrap);
    const Image& image = level(i);
    // In texel units of this level; rows run downwards while t runs upwards.
    const float w = float(image.width), h = float(image.height);
    const float x = st.x * w - 0.5f, y = (1 - st.y) * h - 0.5f;
    const Vec2 a(axis0.x * w, -axis0.y * h), b(axis1.x * w, -axis1.y * h);
    // The ellipse A dx^2 + B dx dy + C dy^2 < 1 that the two axes span, grown by a texel so
    // that it never falls between texel centres.
    float A = a.y * a.y + b.y * b.y + 1, B = -2 * (a.x * a.y + b.x * b.y),
          C = a.x * a.x + b.x * b.x + 1;
    const float invF = 1 / (A * C - B * B * 0.25f);
    A *= invF;
    B *= invF;
    C *= invF;
    const float det = 4 * A * C - B * B;
    if (!(det > 0) || !std::isfinite(x) || !std::isfinite(y))
        return bilinearLookup(image, st, wrap);
    const float halfX = 2 * std::sqrt(C / det), halfY = 2 * std::sqrt(A / det);
    // An ellipse wider than a few hundred texels (a huge maxanisotropy) reads the next level.
    if (halfX * halfY > 4096.0f && i + 1 < levels()) return ewa(i + 1, st, axis0, axis1, wrap);
    // Far-away coordinates are brought near the image first (exactly, by fmod, for Repeat;
    // for Clamp and Black, no nearer than the ellipse's reach outside the edge, which
    // reads the same texels), so that the texel indices fit an int.
    float cx = x, cy = y;
    if (wrap == WrapMode::Repeat) {
        cx = std::fmod(cx, w);
        cy = std::fmod(cy, h);
        if (cx < 0) cx += w;
        if (cy < 0) cy += h;
    } else {
        cx = clamp(cx, -halfX - 2.0f, w + halfX + 1.0f);
        cy = clamp(cy, -halfY - 2.0f, h + halfY + 1.0f);
    }
    const int x0 = int(std::ceil(cx - halfX)), x1 = int(std::floor(cx + halfX));
    const int y0 = int(std::ceil(cy - halfY)), y1 = int(std::floor(cy + halfY));
    const auto& table = ewaWeights();
    Color sum;
    float weights = 0;
    for (int ty = y0; ty <= y1; ++ty) {
        const float dy = float(ty) - cy;
        for (int tx = x0; tx <= x1; ++tx) {
            const float dx = float(tx) - cx;
            const float r2 = A * dx * dx + B * dx * dy + C * dy * dy;
            if (!(r2 < 1)) continue;
            const float weight =
                table[size_t(std::min(int(r2 * kWeightTableSize), kWeightTableSize - 1))];
            if (const Color* c = texel(image, tx, ty, wrap)) sum += *c * weight;
            weights += weight;
        }
    }
    return weights > 0 ? sum / weights : bilinearLookup(image, st, wrap);
}

Color MipMap::lookup(Vec2 st, Vec2 dstdx, Vec2 dstdy, WrapMode wrap,
                     const MipFilter& filter) const {
    if (filter.trilinear) {
        const float width = 2 * std::max(std::max(std::abs(dstdx.x), std::abs(dstdx.y)),
                                         std::max(std::abs(dstdy.x), std::abs(dstdy.y)));
        return trilinear(st, width, wrap);
    }
    Vec2 major = dstdx, minor = dstdy;
    if (lengthSquared2(major) < lengthSquared2(minor)) std::swap(major, minor);
    const float majorLength = std::sqrt(lengthSquared2(major));
    float minorLength = std::sqrt(lengthSquared2(minor));
    if (!(minorLength > 0) || !std::isfinite(majorLength)) return bilinearLookup(*m_base, st, wrap);
    // A very long ellipse would average a whole row of texels: its short axis is stretched
    // until the anisotropy is maxanisotropy, giving a coarser level instead.
    if (minorLength * filter.maxAnisotropy < majorLength) {
        const float scale = majorLength / (minorLength * filter.maxAnisotropy);
        minor = minor * scale;
        minorLength *= scale;
    }
    const float finest = float(std::max(m_base->width, m_base->height));
    // minorLength is positive and finite here, so the level is a number.
    const float lod = clamp(std::log2(minorLength * finest), 0.0f, float(levels() - 1));
    const int i = int(lod);
    const float f = lod - float(i);
    return ewa(i, st, major, minor, wrap) * (1 - f) + ewa(i + 1, st, major, minor, wrap) * f;
}

std::shared_ptr<const MipMap> mipMapShared(const std::shared_ptr<const Image>& image) {
    // Keyed by the image: a MIP map holds its image, so the key cannot be reused while the
    // entry lives.
    static WeakCache<const Image*, MipMap> cache;
    return cache.get(image.get(), [&] { return std::make_shared<const MipMap>(image); });
}

}  // namespace viscache
