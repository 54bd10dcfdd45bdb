#pragma once
// Textures are functions of the surface uv (and of the pixel's uv footprint, which only sets
// how much of an image is averaged): the visibility cache stores (material, uv) per texel and
// must be able to shade from them alone.

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <memory>

#include "viscache/scene/tex_coord.h"
#include "viscache/util/math.h"

namespace viscache {

/// A texture of values T (Color or float) looked up by surface uv.
template <typename T>
class Texture {
public:
    virtual ~Texture() = default;
    /// Value at texture coordinates `tc.uv` (v = 0 is the bottom of an image, as in pbrt),
    /// filtered over the footprint `tc.dx`, `tc.dy` where the texture is an image.
    virtual T eval(const TexCoord& tc) const = 0;
    /// Textures one eval() visits, this one included (composites add their inputs').
    virtual uint64_t lookups() const { return 1; }
    /// True if eval() reads tc.dx / tc.dy (an image map is reachable): callers may then skip
    /// computing the footprint for everything else.
    virtual bool filtersFootprint() const { return false; }
};

/// True if any of `textures` (null ones allowed) filters over the footprint.
template <typename... Textures>
bool anyFiltersFootprint(const Textures&... textures) {
    return ((textures && textures->filtersFootprint()) || ...);
}

/// Textures whose eval() would visit more textures than this are refused when built: a long
/// chain of scale/mix textures would recurse that deep on every lookup, and a chain whose
/// links share their inputs doubles the work per link.
inline constexpr uint64_t kMaxTextureLookups = 4096;

/// 1 + the sum of `inputs`, saturating just past kMaxTextureLookups (so it cannot wrap).
inline uint64_t compositeLookups(std::initializer_list<uint64_t> inputs) {
    uint64_t sum = 1;
    for (uint64_t n : inputs) sum = std::min(sum + n, kMaxTextureLookups + 1);
    return sum;
}

using ColorTexture = Texture<Color>;
using FloatTexture = Texture<float>;
using ColorTexturePtr = std::shared_ptr<const ColorTexture>;
using FloatTexturePtr = std::shared_ptr<const FloatTexture>;

}  // namespace viscache
