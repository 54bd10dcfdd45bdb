#pragma once
// Display of a linear image: exposure, a tone curve and sRGB encoding, 8 bits a channel. Only
// what is shown; saved images stay linear.

#include <cstdint>
#include <vector>

#include "view_settings.h"
#include "viscache/scene/image.h"

namespace viscache::view {

/// `image` as RGBA bytes (alpha 255), row by row: scaled by 2^exposure, through `curve`
/// (clamp: none; Reinhard: c / (1 + c); ACES: Narkowicz's fit of the ACES film curve) and
/// encoded as sRGB.
std::vector<uint8_t> toneMap(const Image& image, float exposure, ToneMap curve);

}  // namespace viscache::view
