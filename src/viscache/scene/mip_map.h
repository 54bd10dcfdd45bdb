#pragma once
// An image map's pyramid of prefiltered levels and pbrt-v3's two ways of reading it over a
// footprint: trilinear (an isotropic width, between two levels) and EWA (Heckbert's
// elliptically weighted average over the footprint's ellipse, with a Gaussian weight,
// anisotropy capped at `maxanisotropy`).

#include <memory>
#include <vector>

#include "viscache/scene/image.h"
#include "viscache/util/math.h"

namespace viscache {

/// How image lookups outside [0, 1] behave.
enum class WrapMode { Repeat, Clamp, Black };

/// Bilinear lookup of `image` at texture coordinates st, v = 0 being the bottom row (pbrt
/// flips images on load; our Image keeps row 0 at the top): pixel centres sit at
/// x = s W - 0.5, y = (1 - t) H - 0.5.
Color bilinearLookup(const Image& image, Vec2 st, WrapMode wrap);

/// How an image map averages over a footprint (pbrt-v3's imagemap "trilinear" and
/// "maxanisotropy"; EWA is its default).
struct MipFilter {
    bool trilinear = false;
    float maxAnisotropy = 8.0f;
};

/// Levels of an image, each half the previous one's size (rounded down, at least 1) and each
/// texel the area-weighted mean of the texels it covers, so every level keeps the image's mean.
class MipMap {
public:
    /// Throws Error when the levels would not fit in memory.
    explicit MipMap(std::shared_ptr<const Image> image);

    int levels() const { return int(m_levels.size()); }
    const Image& level(int i) const { return i == 0 ? *m_base : m_levels[size_t(i)]; }

    /// The image's value at st averaged over the footprint spanned by dst/dx and dst/dy (in st
    /// units per pixel). A zero footprint is a bilinear lookup of the finest level.
    Color lookup(Vec2 st, Vec2 dstdx, Vec2 dstdy, WrapMode wrap, const MipFilter& filter) const;

private:
    /// Trilinear: bilinear lookups of the two levels around `width` (st units), blended.
    Color trilinear(Vec2 st, float width, WrapMode wrap) const;

    /// EWA on level `i` over the ellipse of the two axes (st units).
    Color ewa(int i, Vec2 st, Vec2 axis0, Vec2 axis1, WrapMode wrap) const;

    std::shared_ptr<const Image> m_base;
    std::vector<Image> m_levels;  // [0] is empty: level 0 is m_base
};

/// The MIP map of `image`, built once and shared by every texture of the image (weakly held,
/// as images are: scene/image_cache.h).
std::shared_ptr<const MipMap> mipMapShared(const std::shared_ptr<const Image>& image);

}  // namespace viscache
