#include "viscache/render/film.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "viscache/util/error.h"
#include "viscache/util/memory.h"

namespace viscache {

namespace {

/// `width`, once a film of width x height is known to fit (checked before any member allocates).
int checkedWidth(int width, int height) {
    if (width <= 0 || height <= 0)
        throw Error(fmt::format("film resolution must be positive, got {}x{}", width, height));
    requireFilmMemory(width, height, "");
    return width;
}

/// Where no filter reaches: a pending slot without a sample.
const Film::PendingSample kNoSample = {Vec2(-1e30f, -1e30f), Color()};

}  // namespace

double filmBytes(int width, int height) {
    constexpr double kPerPixel = sizeof(std::array<FixedSum, 3>) + sizeof(FixedSum) +
                                 sizeof(uint32_t) + sizeof(Vec2) + 2 * sizeof(Color) + 3;
    return double(width) * double(height) * kPerPixel;
}

void requireFilmMemory(int width, int height, const std::string& where) {
    requireMemory(filmBytes(width, height), fmt::format("{}{}a film of {}x{} pixels", where,
                                                        where.empty() ? "" : ": ", width, height));
}

std::string toString(FilterSampling sampling) {
    return sampling == FilterSampling::kSplat ? "splat" : "importance";
}

Film::Film(int width, int height, const PixelFilter& filter, FilterSampling sampling)
    : m_width(checkedWidth(width, height)),
      m_height(height),
      m_filter(filter),
      m_sampling(sampling),
      m_sum(size_t(width) * height, {0, 0, 0}),
      m_weight(size_t(width) * height, 0),
      m_count(size_t(width) * height, 0) {
    if (sampling != FilterSampling::kSplat) return;
    // A sample of pixel q lies in [q, q + 1); pixel p's filter reaches it where it is within
    // the radius of p + 0.5, so from q = p - ceil(r - 0.5) to p + ceil(r - 0.5). The radius
    // is capped where it would reach past the image anyway.
    const Vec2 r = filter.desc().radius;
    m_reachX = int(std::ceil(std::min(r.x, float(width) + 1.0f) - 0.5f));
    m_reachY = int(std::ceil(std::min(r.y, float(height) + 1.0f) - 0.5f));
    if (m_reachX > 0 || m_reachY > 0) m_pending.resize(size_t(width) * height, kNoSample);
}

// The filter is separable: a sample's weight for pixel (x, y) is its weight for column x
// times its weight for row y. Each band of rows works those out once per sample it reaches
// (its own rows and reachY either side), not once per pixel and sample. 16 rows keep the
// halo's share small for the usual radii (1-2 pixels) and a band's tables in the cache; a
// filter so wide that they would pass kMostTableFloats per thread is evaluated per pixel
// and sample instead, the same products.
namespace {
constexpr int kBandRows = 16;
constexpr size_t kMostTableFloats = size_t(1) << 22;
}  // namespace

void Film::finishPass() {
    if (m_pending.empty()) return;
    const bool tabulate = size_t(kBandRows + 2 * m_reachY) * size_t(m_width) *
                              size_t(2 * m_reachX + 2 * m_reachY + 2) <=
                          kMostTableFloats;
    tbb::parallel_for(0, (m_height + kBandRows - 1) / kBandRows, [&](int band) {
        splatBand(band * kBandRows, std::min(m_height, (band + 1) * kBandRows), tabulate);
    });
    // A pixel left without a sample next pass (its sample was NaN and discarded, say) must
    // not splat this one again.
    std::fill(m_pending.begin(), m_pending.end(), kNoSample);
}

void Film::splatBand(int yBegin, int yEnd, bool tabulate) {
    const int spanX = 2 * m_reachX + 1, spanY = 2 * m_reachY + 1;
    const int qBegin = std::max(0, yBegin - m_reachY);
    const int qEnd = std::min(m_height, yEnd + m_reachY);
    static thread_local std::vector<float> columnWeights, rowWeights;
    columnWeights.resize(tabulate ? size_t(qEnd - qBegin) * m_width * spanX : 0);
    rowWeights.resize(tabulate ? size_t(qEnd - qBegin) * m_width * spanY : 0);
    for (int qy = qBegin; tabulate && qy < qEnd; ++qy)
        for (int qx = 0; qx < m_width; ++qx) {
            const Vec2 raster = m_pending[size_t(qy) * m_width + qx].raster;
            const size_t q = size_t(qy - qBegin) * m_width + qx;
            for (int j = 0; j < spanX; ++j) {
                const float centre = float(qx - m_reachX + j) + 0.5f;
                columnWeights[q * spanX + j] = m_filter.evaluate1D(raster.x - centre, 0);
            }
            for (int j = 0; j < spanY; ++j) {
                const float centre = float(qy - m_reachY + j) + 0.5f;
                rowWeights[q * spanY + j] = m_filter.evaluate1D(raster.y - centre, 1);
            }
        }
    // Sample q (at qx, qy) for pixel (x, y): column x - qx + reachX of its span, row
    // y - qy + reachY; PixelFilter::evaluate's product.
    auto weightOf = [&](const PendingSample& s, int qx, int qy, int x, int y) -> float {
        if (!tabulate) return m_filter.evaluate(s.raster - Vec2(float(x) + 0.5f, float(y) + 0.5f));
        const size_t q = size_t(qy - qBegin) * m_width + qx;
        return columnWeights[q * spanX + size_t(x - qx + m_reachX)] *
               rowWeights[q * spanY + size_t(y - qy + m_reachY)];
    };
    for (int y = yBegin; y < yEnd; ++y) {
        const int y0 = std::max(0, y - m_reachY), y1 = std::min(m_height - 1, y + m_reachY);
        for (int x = 0; x < m_width; ++x) {
            const int x0 = std::max(0, x - m_reachX), x1 = std::min(m_width - 1, x + m_reachX);
            double sum[3] = {0, 0, 0}, weight = 0;
            for (int qy = y0; qy <= y1; ++qy)
                for (int qx = x0; qx <= x1; ++qx) {
                    const PendingSample& s = m_pending[size_t(qy) * m_width + qx];
                    const double w = weightOf(s, qx, qy, x, y);
                    if (w == 0.0) continue;
                    sum[0] += w * s.value.r;
                    sum[1] += w * s.value.g;
                    sum[2] += w * s.value.b;
                    weight += w;
                }
            const size_t i = size_t(y) * m_width + x;
            for (int c = 0; c < 3; ++c) m_sum[i][c] += toFixed(sum[c]);
            m_weight[i] += toFixed(weight);
        }
    }
}

Color Film::pixel(int x, int y) const {
    size_t i = size_t(y) * m_width + x;
    if (m_weight[i] == 0) return {};
    const double inv = 1.0 / fromFixed(m_weight[i]);
    return {float(fromFixed(m_sum[i][0]) * inv), float(fromFixed(m_sum[i][1]) * inv),
            float(fromFixed(m_sum[i][2]) * inv)};
}

Image Film::toImage() const {
    Image image;
    image.width = m_width;
    image.height = m_height;
    image.pixels.resize(size_t(m_width) * m_height);
    for (int y = 0; y < m_height; ++y)
        for (int x = 0; x < m_width; ++x) image.at(x, y) = pixel(x, y);
    return image;
}

void Film::clear() {
    std::fill(m_pending.begin(), m_pending.end(), kNoSample);
    std::fill(m_sum.begin(), m_sum.end(), std::array<FixedSum, 3>{0, 0, 0});
    std::fill(m_weight.begin(), m_weight.end(), 0);
    std::fill(m_count.begin(), m_count.end(), 0u);
}

void Film::add(const Film& other) {
    if (other.m_width != m_width || other.m_height != m_height)
        throw Error(fmt::format("cannot add a {}x{} film to a {}x{} one", other.m_width,
                                other.m_height, m_width, m_height));
    for (size_t i = 0; i < m_count.size(); ++i) {
        for (int c = 0; c < 3; ++c) m_sum[i][c] += other.m_sum[i][c];
        m_weight[i] += other.m_weight[i];
        m_count[i] += other.m_count[i];
    }
}

float linearToSrgb(float v) {
    v = clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

void writeDisplayImage(const std::string& path, int width, int height, int channels,
                       const uint8_t* pixels) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(path + ": cannot write image: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    if (!out->open(path, spec)) throw Error(path + ": cannot write image: " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UINT8, pixels) || !out->close())
        throw Error(path + ": writing the image failed: " + out->geterror());
}

void writeImage(const Image& image, const std::string& path, const ImageMetadata& metadata) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw Error(path + ": cannot write image: " + OIIO::geterror());
    std::string format = out->format_name();
    bool linear = format == "openexr" || format == "hdr" || format == "pfm";
    OIIO::ImageSpec spec(image.width, image.height, 3,
                         linear ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    for (const auto& [key, value] : metadata) spec.attribute(key, value);
    if (!linear) spec.attribute("oiio:ColorSpace", "sRGB");
    if (!out->open(path, spec)) throw Error(path + ": cannot write image: " + out->geterror());
    bool ok;
    if (linear) {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    } else {
        std::vector<uint8_t> bytes(image.pixels.size() * 3);
        for (size_t i = 0; i < image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                float v = image.pixels[i][c];
                if (!std::isfinite(v)) v = 0.0f;
                bytes[3 * i + c] = uint8_t(std::lround(linearToSrgb(v) * 255.0f));
            }
        ok = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    }
    if (!ok || !out->close()) throw Error(path + ": writing the image failed: " + out->geterror());
}

ImageMetadata readImageMetadata(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error(path + ": cannot read image: " + OIIO::geterror());
    ImageMetadata result;
    for (const OIIO::ParamValue& p : in->spec().extra_attribs)
        if (p.type() == OIIO::TypeDesc::STRING) result[p.name().string()] = p.get_string();
    in->close();
    return result;
}

}  // namespace viscache
