#include "tone_map.h"

#include <cmath>

#include "viscache/render/film.h"

namespace viscache::view {

namespace {

float curveOf(float c, ToneMap curve) {
    switch (curve) {
        case ToneMap::kClamp:
            return c;
        case ToneMap::kReinhard:
            return c / (1.0f + c);
        case ToneMap::kAces:  // Narkowicz 2015
            return (c * (2.51f * c + 0.03f)) / (c * (2.43f * c + 0.59f) + 0.14f);
    }
    return c;
}

}  // namespace

std::vector<uint8_t> toneMap(const Image& image, float exposure, ToneMap curve) {
    std::vector<uint8_t> rgba(image.pixels.size() * 4, 255);
    const float scale = std::exp2(exposure);
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float v = image.pixels[i][c] * scale;
            if (!std::isfinite(v) || v < 0.0f) v = 0.0f;
            rgba[4 * i + c] = uint8_t(std::lround(linearToSrgb(curveOf(v, curve)) * 255.0f));
        }
    return rgba;
}

}  // namespace viscache::view
