#include "viscache/scene/pixel_filter.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "viscache/util/error.h"

namespace viscache {

namespace {

float sinc(float x) {
    x = std::abs(x);
    if (x < 1e-5f) return 1.0f;
    return std::sin(kPi * x) / (kPi * x);
}

/// pbrt-v3's Mitchell1D, for x in units of the radius.
float mitchell1D(float x, float b, float c) {
    x = std::abs(2.0f * x);
    if (x > 2.0f) return 0.0f;
    if (x > 1.0f)
        return ((-b - 6 * c) * x * x * x + (6 * b + 30 * c) * x * x + (-12 * b - 48 * c) * x +
                (8 * b + 24 * c)) *
               (1.0f / 6.0f);
    return ((12 - 9 * b - 6 * c) * x * x * x + (-18 + 12 * b + 6 * c) * x * x + (6 - 2 * b)) *
           (1.0f / 6.0f);
}

}  // namespace

PixelFilterDesc defaultFilter(FilterType type) {
    PixelFilterDesc d;
    d.type = type;
    const float r = type == FilterType::kBox ? 0.5f : type == FilterType::kSinc ? 4.0f : 2.0f;
    d.radius = Vec2(r, r);
    return d;
}

std::optional<FilterType> parseFilterType(const std::string& name) {
    if (name == "box") return FilterType::kBox;
    if (name == "triangle") return FilterType::kTriangle;
    if (name == "gaussian") return FilterType::kGaussian;
    if (name == "mitchell") return FilterType::kMitchell;
    if (name == "sinc") return FilterType::kSinc;
    return std::nullopt;
}

std::string toString(FilterType type) {
    switch (type) {
        case FilterType::kBox:
            return "box";
        case FilterType::kTriangle:
            return "triangle";
        case FilterType::kGaussian:
            return "gaussian";
        case FilterType::kMitchell:
            return "mitchell";
        case FilterType::kSinc:
            return "sinc";
    }
    return "?";
}

void checkFilter(const PixelFilterDesc& desc) {
    for (int axis = 0; axis < 2; ++axis) {
        const float r = (axis == 0 ? desc.radius.x : desc.radius.y);
        if (!(r > 0.0f) || !std::isfinite(r))
            throw Error(fmt::format("{} filter: its {} must be positive, got {}",
                                    toString(desc.type), axis == 0 ? "xwidth" : "ywidth", r));
    }
    if (desc.type == FilterType::kGaussian && !(desc.alpha > 0.0f && std::isfinite(desc.alpha)))
        throw Error(fmt::format("gaussian filter: alpha must be positive, got {}", desc.alpha));
    if (desc.type == FilterType::kSinc && !(desc.tau > 0.0f && std::isfinite(desc.tau)))
        throw Error(fmt::format("sinc filter: tau must be positive, got {}", desc.tau));
}

PixelFilter::PixelFilter(const PixelFilterDesc& desc) : m_desc(desc) {
    checkFilter(desc);
    for (int axis = 0; axis < 2; ++axis) {
        const float r = (axis == 0 ? desc.radius.x : desc.radius.y);
        m_gaussianEdge[axis] = std::exp(-m_desc.alpha * r * r);
    }
    if (desc.type == FilterType::kBox || desc.type == FilterType::kTriangle) return;
    // The others are sampled from a table of |f| over cells of the axis.
    for (int axis = 0; axis < 2; ++axis) {
        const float r = (axis == 0 ? desc.radius.x : desc.radius.y);
        // At most kMostCells, so that a huge width in a file costs no more than that.
        const int cells =
            int(std::clamp(std::ceil(double(kCellsPerPixel) * r), 16.0, double(kMostCells)));
        Table& t = m_tables[axis];
        t.cdf.assign(size_t(cells) + 1, 0.0f);
        t.sign.resize(size_t(cells));
        double sum = 0.0;
        std::vector<double> running(size_t(cells) + 1, 0.0);
        for (int i = 0; i < cells; ++i) {
            const float x = -r + (float(i) + 0.5f) * (2.0f * r / float(cells));
            const float f = evaluate1D(x, axis);
            t.sign[size_t(i)] = f < 0.0f ? -1.0f : 1.0f;
            sum += std::abs(double(f));
            running[size_t(i) + 1] = sum;
        }
        if (!(sum > 0.0))
            throw Error(fmt::format("{} filter: it is zero everywhere", toString(desc.type)));
        for (int i = 1; i <= cells; ++i) t.cdf[size_t(i)] = float(running[size_t(i)] / sum);
        t.cdf.back() = 1.0f;
    }
}

float PixelFilter::evaluate1D(float x, int axis) const {
    const float r = (axis == 0 ? m_desc.radius.x : m_desc.radius.y);
    if (std::abs(x) > r) return 0.0f;
    switch (m_desc.type) {
        case FilterType::kBox:
            return 1.0f;
        case FilterType::kTriangle:
            return r - std::abs(x);
        case FilterType::kGaussian:
            return std::max(0.0f, std::exp(-m_desc.alpha * x * x) - m_gaussianEdge[axis]);
        case FilterType::kMitchell:
            return mitchell1D(x / r, m_desc.b, m_desc.c);
        case FilterType::kSinc:
            return sinc(x) * sinc(x / m_desc.tau);
    }
    return 0.0f;
}

float PixelFilter::sampleAxis(float u, int axis, float* sign) const {
    const float r = (axis == 0 ? m_desc.radius.x : m_desc.radius.y);
    *sign = 1.0f;
    switch (m_desc.type) {
        case FilterType::kBox:
            return -r + 2.0f * r * u;
        case FilterType::kTriangle:
            // Inverse of the tent's CDF.
            return u < 0.5f ? -r + r * std::sqrt(2.0f * u) : r - r * std::sqrt(2.0f - 2.0f * u);
        default:
            break;
    }
    const Table& t = m_tables[axis];
    const size_t cells = t.sign.size();
    // The cell whose CDF interval holds u, then uniformly within it.
    size_t i = size_t(std::upper_bound(t.cdf.begin(), t.cdf.end(), u) - t.cdf.begin());
    i = std::clamp<size_t>(i, 1, cells) - 1;
    const float width = t.cdf[i + 1] - t.cdf[i];
    const float within = width > 0.0f ? std::clamp((u - t.cdf[i]) / width, 0.0f, 1.0f) : 0.5f;
    *sign = t.sign[i];
    return std::clamp(-r + (float(i) + within) * (2.0f * r / float(cells)), -r, r);
}

PixelFilter::Sample PixelFilter::sample(Vec2 u) const {
    float sx, sy;
    const float x = sampleAxis(u.x, 0, &sx), y = sampleAxis(u.y, 1, &sy);
    return {Vec2(x, y), sx * sy};
}

}  // namespace viscache
