#pragma once
// The image being rendered: per-pixel weighted sums of radiance samples drawn through the
// pixel filter (filter importance sampling, scene/pixel_filter.h), and writing it out as
// linear EXR or sRGB PNG through OpenImageIO.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "viscache/scene/image.h"
#include "viscache/scene/pixel_filter.h"
#include "viscache/util/math.h"

namespace viscache {

/// Extra attributes written into an image file's header (EXR keeps them all).
using ImageMetadata = std::map<std::string, std::string>;

/// Accumulates samples per pixel. Each pixel is written by one thread at a time (tiles).
class Film {
public:
    /// Throws Error when the film would not fit in this machine's memory (filmBytes).
    /// `filter`: how a pixel's samples are placed and weighted (default: pbrt's box of one
    /// pixel, radius 0.5).
    Film(int width, int height, const PixelFilter& filter = PixelFilter());

    /// Where a sample of pixel (x, y) drawn from u in [0,1)^2 lies (continuous raster
    /// coordinates) and the weight it is added with.
    struct SamplePoint {
        Vec2 raster;
        float weight;
    };
    SamplePoint samplePoint(int x, int y, Vec2 u) const {
        const PixelFilter::Sample s = m_filter.sample(u);
        return {Vec2(float(x) + 0.5f + s.offset.x, float(y) + 0.5f + s.offset.y), s.weight};
    }

    /// Adds one radiance sample to pixel (x, y) with its samplePoint weight.
    void addSample(int x, int y, Color value, float weight = 1.0f) {
        size_t i = size_t(y) * m_width + x;
        m_sum[i][0] += double(weight) * value.r;
        m_sum[i][1] += double(weight) * value.g;
        m_sum[i][2] += double(weight) * value.b;
        m_weight[i] += weight;
        m_count[i] += 1;
    }
    /// Weighted mean of the samples of pixel (x, y) (black if their weights sum to 0).
    Color pixel(int x, int y) const;
    const PixelFilter& filter() const { return m_filter; }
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
    PixelFilter m_filter;
    std::vector<std::array<double, 3>> m_sum;  // double: thousands of passes stay exact enough
    std::vector<double> m_weight;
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
