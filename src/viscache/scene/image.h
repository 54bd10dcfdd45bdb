#pragma once
// RGB float images read through OpenImageIO (textures and environment maps).

#include <string>
#include <vector>

#include "viscache/util/error.h"
#include "viscache/util/math.h"

namespace viscache {

/// Linear RGB image; row 0 is the top row of the file as an image viewer shows it.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<Color> pixels;  ///< width * height, row-major

    const Color& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
    Color& at(int x, int y) { return pixels[size_t(y) * width + x]; }
};

/// Reads any image OpenImageIO can read (TGA, PNG, EXR, PFM, ...) as linear RGB.
/// `srgbToLinear` decodes the sRGB transfer curve (pbrt's "gamma" for 8-bit files).
/// Throws MissingFileError if the file is absent, Error (naming the file and OpenImageIO's
/// message) if it cannot be decoded; `where` (default: unknown) prefixes both messages.
Image loadImage(const std::string& path, bool srgbToLinear, const SourceLocation& where = {});

}  // namespace viscache
