#pragma once
// The image being rendered: per-pixel weighted sums of radiance samples reconstructed with the
// pixel filter, splatted as pbrt-v3's film does or drawn from it (filter importance sampling,
// scene/pixel_filter.h), and writing it out as linear EXR or sRGB PNG through OpenImageIO.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "viscache/scene/image.h"
#include "viscache/scene/pixel_filter.h"
#include "viscache/util/math.h"

namespace viscache {

/// A film's sums, kept exactly: each term is rounded once to a multiple of 2^-kFixedPointBits
/// and the sums are integers, so the same terms give the same sum in any order or grouping.
/// Films of passes rendered apart (MPI ranks) then add up, bit for bit, to the film of one
/// process. 2^-48 is below 1e-14: no radiance a scene gives is rounded visibly. A term is
/// held to 2^52 (4.5e15; a sample beyond that is a firefly whatever its value), so that
/// 2^127 leaves room for 2^27 such terms in a pixel and no conversion or sum overflows.
using FixedSum = __int128;
inline constexpr int kFixedPointBits = 48;
/// x rounded to the nearest multiple of 2^-kFixedPointBits, held to +-2^52 (x finite).
inline FixedSum toFixed(double x) {
    constexpr double kLimit = 0x1p100;  // 2^52 in units of 2^-48
    const double scaled = std::clamp(std::ldexp(x, kFixedPointBits), -kLimit, kLimit);
    // Most terms fit 64 bits, whose conversion is one instruction; the rest take libgcc's.
    if (std::abs(scaled) < 9.2e18) return FixedSum(int64_t(std::nearbyint(scaled)));
    return FixedSum(std::nearbyint(scaled));
}
inline double fromFixed(FixedSum v) { return std::ldexp(double(v), -kFixedPointBits); }

/// Extra attributes written into an image file's header (EXR keeps them all).
using ImageMetadata = std::map<std::string, std::string>;

/// How the film uses its pixel filter.
enum class FilterSampling {
    /// pbrt-v3's film: a pixel's sample lies uniformly in the pixel and adds f(offset) times
    /// its value to every pixel whose filter reaches it. Neighbours share samples, so each
    /// pixel averages more of them: at pbrt's triangle filter of radius 1, 2.25 samples' worth
    /// per pass, and a per-pixel variance of 0.44 of kImportance's (the noise is correlated
    /// over the filter's width instead).
    kSplat,
    /// pbrt-v4's way: the offset is drawn from |f| and weighted sign(f); a pixel averages only
    /// its own samples, so its noise is its own.
    kImportance,
};

/// "splat" / "importance".
std::string toString(FilterSampling sampling);

/// Accumulates samples per pixel. Each pixel is written by one thread at a time (tiles); a
/// pass's samples reach their neighbours (kSplat) only in finishPass(), in a fixed order, so
/// an image is the same for any thread schedule.
class Film {
public:
    /// Throws Error when the film would not fit in this machine's memory (filmBytes).
    /// `filter`: how samples are weighted (default: pbrt's box of one pixel, radius 0.5,
    /// which gives the same image in both samplings).
    Film(int width, int height, const PixelFilter& filter = PixelFilter(),
         FilterSampling sampling = FilterSampling::kSplat);

    /// Where a sample of pixel (x, y) drawn from u in [0,1)^2 lies (continuous raster
    /// coordinates) and the weight it is added with.
    struct SamplePoint {
        Vec2 raster;
        float weight;
    };
    SamplePoint samplePoint(int x, int y, Vec2 u) const {
        if (m_sampling == FilterSampling::kSplat)
            return {Vec2(float(x) + u.x, float(y) + u.y), 1.0f};
        const PixelFilter::Sample s = m_filter.sample(u);
        return {Vec2(float(x) + 0.5f + s.offset.x, float(y) + 0.5f + s.offset.y), s.weight};
    }

    /// Adds pixel (x, y)'s radiance sample at `point` (from samplePoint). With kSplat it
    /// waits for finishPass(); at most one sample per pixel and pass.
    void addSample(int x, int y, const SamplePoint& point, Color value) {
        size_t i = size_t(y) * m_width + x;
        m_count[i] += 1;
        if (!m_pending.empty()) {  // kSplat with a filter that reaches neighbours
            m_pending[i] = {point.raster, value};
            return;
        }
        // Alone in its pixel (importance sampling, or a filter that reaches no neighbour):
        // added at once with its weight.
        const double w =
            m_sampling == FilterSampling::kSplat
                ? double(m_filter.evaluate(point.raster - Vec2(float(x) + 0.5f, float(y) + 0.5f)))
                : double(point.weight);
        m_sum[i][0] += toFixed(w * value.r);
        m_sum[i][1] += toFixed(w * value.g);
        m_sum[i][2] += toFixed(w * value.b);
        m_weight[i] += toFixed(w);
    }
    /// Ends a pass: with kSplat, each pixel gathers the pass's samples of the pixels around
    /// it that its filter reaches (in parallel, a fixed order per pixel). Every pixel must
    /// have had its sample of the pass.
    void finishPass();
    /// Weighted mean of the samples of pixel (x, y) (black if their weights sum to 0).
    Color pixel(int x, int y) const;
    const PixelFilter& filter() const { return m_filter; }
    FilterSampling sampling() const { return m_sampling; }
    /// The current estimate as an image.
    Image toImage() const;
    /// Samples per pixel accumulated since the last clear (every pass gives each pixel one).
    uint32_t samplesPerPixel() const { return m_count.empty() ? 0 : m_count[0]; }
    /// Forgets every sample (a moved camera restarts accumulation).
    void clear();
    /// Adds the samples of `other` (same size; its passes disjoint from this film's): the
    /// sum is exact, so the result does not depend on which film rendered which pass.
    void add(const Film& other);

    /// The exact sums, for reductions across processes (MPI): per pixel 3 colour sums and
    /// the weight sum, and the sample counts.
    FixedSum* colourSums() { return m_sum.data()->data(); }
    FixedSum* weightSums() { return m_weight.data(); }
    uint32_t* sampleCounts() { return m_count.data(); }
    size_t pixelCount() const { return m_count.size(); }

    int width() const { return m_width; }
    int height() const { return m_height; }

    /// A sample waiting for finishPass (kSplat with a filter wider than its pixel).
    struct PendingSample {
        Vec2 raster;
        Color value;
    };

private:
    /// Rows [yBegin, yEnd) gather the pass's samples that their pixels' filters reach
    /// (finishPass); `tabulate`: from each sample's column and row weights, worked out once.
    void splatBand(int yBegin, int yEnd, bool tabulate);

    int m_width, m_height;
    PixelFilter m_filter;
    FilterSampling m_sampling;
    /// Pixels on each side whose samples a pixel's filter can reach (kSplat).
    int m_reachX = 0, m_reachY = 0;
    /// kSplat with a reach beyond the pixel: this pass's samples (empty otherwise).
    std::vector<PendingSample> m_pending;
    std::vector<std::array<FixedSum, 3>> m_sum;
    std::vector<FixedSum> m_weight;
    std::vector<uint32_t> m_count;
};

/// Bytes a film of width x height pixels holds while rendering and writing its image (sums,
/// counts, a pass's samples, the image and its 8-bit copy): what is checked against memory
/// before allocating.
double filmBytes(int width, int height);

/// Throws Error "`where`: a film of WxH pixels needs ..., more than this machine's ..." when
/// filmBytes(width, height) exceeds physical memory; `where` names the input that asked for it.
void requireFilmMemory(int width, int height, const std::string& where);
/// The largest image side the command line and the API accept: 16384^2 pixels of film need
/// 6 GiB, so a side beyond it is a typo, not a render.
inline constexpr int kMaxImageSide = 16384;

/// Writes `image` to `path`: linear float RGB for .exr (with `metadata` as string attributes),
/// sRGB-encoded 8-bit for .png/.jpg. Throws Error naming the file when it cannot be written.
void writeImage(const Image& image, const std::string& path, const ImageMetadata& metadata = {});

/// Reads the string attributes of an image file (for tests and `viscache diff`).
ImageMetadata readImageMetadata(const std::string& path);

/// sRGB transfer function (linear [0,1] -> encoded [0,1]).
float linearToSrgb(float v);
/// Writes 8-bit pixels as they are (already display-encoded: a window's screenshot) to `path`
/// (PNG or any 8-bit format OpenImageIO writes): `channels` bytes a pixel, row by row from
/// the top. Error naming the file when it cannot.
void writeDisplayImage(const std::string& path, int width, int height, int channels,
                       const uint8_t* pixels);

}  // namespace viscache
