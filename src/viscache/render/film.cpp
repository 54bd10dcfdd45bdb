#include "viscache/render/film.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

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

}  // namespace

double filmBytes(int width, int height) {
    constexpr double kPerPixel =
        sizeof(std::array<double, 3>) + sizeof(double) + sizeof(uint32_t) + sizeof(Color) + 3;
    return double(width) * double(height) * kPerPixel;
}

void requireFilmMemory(int width, int height, const std::string& where) {
    requireMemory(filmBytes(width, height), fmt::format("{}{}a film of {}x{} pixels", where,
                                                        where.empty() ? "" : ": ", width, height));
}

Film::Film(int width, int height, const PixelFilter& filter)
    : m_width(checkedWidth(width, height)),
      m_height(height),
      m_filter(filter),
      m_sum(size_t(width) * height, {0.0, 0.0, 0.0}),
      m_weight(size_t(width) * height, 0.0),
      m_count(size_t(width) * height, 0) {}

Color Film::pixel(int x, int y) const {
    size_t i = size_t(y) * m_width + x;
    if (m_weight[i] == 0.0) return {};
    double inv = 1.0 / m_weight[i];
    return {float(m_sum[i][0] * inv), float(m_sum[i][1] * inv), float(m_sum[i][2] * inv)};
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
    std::fill(m_sum.begin(), m_sum.end(), std::array<double, 3>{0.0, 0.0, 0.0});
    std::fill(m_weight.begin(), m_weight.end(), 0.0);
    std::fill(m_count.begin(), m_count.end(), 0u);
}

float linearToSrgb(float v) {
    v = clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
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
