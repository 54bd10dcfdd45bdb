#pragma once
// Textures are functions of the surface uv only: the visibility cache stores (material, uv)
// per texel and must be able to shade from them alone.

#include <memory>

#include "viscache/util/math.h"

namespace viscache {

/// A texture of values T (Color or float) looked up by surface uv.
template <typename T>
class Texture {
public:
    virtual ~Texture() = default;
    /// Value at texture coordinates `uv` (v = 0 is the bottom of an image, as in pbrt).
    virtual T eval(Vec2 uv) const = 0;
};

using ColorTexture = Texture<Color>;
using FloatTexture = Texture<float>;
using ColorTexturePtr = std::shared_ptr<const ColorTexture>;
using FloatTexturePtr = std::shared_ptr<const FloatTexture>;

}  // namespace viscache
