#pragma once
// The image being rendered: per-pixel sums of radiance samples (box filter over the pixel),
// and writing it out as linear EXR or sRGB PNG through OpenImageIO.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "viscache/scene/image.h"
#include "viscache/util/math.h"

namespace viscache {

/// Extra attributes written into an image file's header (EXR keeps them all).
using ImageMetadata = std::map<std::string, std::string>;

/// Accumulates samples per pixel. Each pixel is written by one thread at a time (tiles).
class Film {
public:
    /// Throws Error when the film would not fit in this machine's memory (filmBytes).
    Film(int width, int height);

    /// Adds one radiance sample to pixel (x, y).
    void addSample(int x, int y, Color value) {
        size_t i = size_t(y) * m_width + x;
        m_sum[i][0] += value.r;
        m_sum[i][1] += value.g;
        m_sum[i][2] += value.b;
        m_count[i] += 1;
    }
    /// Mean of the samples of pixel (x, y) (black if it has none).
    Color pixel(int x, int y) const;
    /// The current estimate as an image.
    Image toImage() const;
    /// Samples per pixel accumulated since the last clear (every pass gives each pixel one).
    uint32_t samplesPerPixel() const { return m_count.empty() ? 0 : m_count[0]; }
    /// Forgets every sample (a moved camera restarts accumulation).
    void clear();

    int width() const { return m_width; }
    int height() const { return m_height; }

private:
    int m_width, m_height;
    std::vector<std::array<double, 3>> m_sum;  // double: thousands of passes stay exact enough
    std::vector<uint32_t> m_count;
};

/// Bytes a film of width x height pixels holds while rendering and writing its image (sums,
/// counts, the image and its 8-bit copy): what is checked against memory before allocating.
double filmBytes(int width, int height);

/// Throws Error "`where`: a film of WxH pixels needs ..., more than this machine's ..." when
/// filmBytes(width, height) exceeds physical memory; `where` names the input that asked for it.
void requireFilmMemory(int width, int height, const std::string& where);

/// Writes `image` to `path`: linear float RGB for .exr (with `metadata` as string attributes),
/// sRGB-encoded 8-bit for .png/.jpg. Throws Error naming the file when it cannot be written.
void writeImage(const Image& image, const std::string& path, const ImageMetadata& metadata = {});

/// Reads the string attributes of an image file (for tests and `viscache diff`).
ImageMetadata readImageMetadata(const std::string& path);

/// sRGB transfer function (linear [0,1] -> encoded [0,1]).
float linearToSrgb(float v);

}  // namespace viscache
