#include "viscache/scene/textures.h"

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
}  // namespace

Color bilinearLookup(const Image& image, Vec2 st, WrapMode wrap) {
    if (image.width <= 0 || image.height <= 0) return {};
    float x = st.x * image.width - 0.5f;
    float y = (1 - st.y) * image.height - 0.5f;
    if (!std::isfinite(x) || !std::isfinite(y)) return {};
    float fx = std::floor(x), fy = std::floor(y);
    // Reduce far-away coordinates first so the int conversion cannot overflow.
    if (wrap == WrapMode::Repeat) {
        fx -= image.width * std::floor(fx / image.width);
        fy -= image.height * std::floor(fy / image.height);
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

}  // namespace viscache
