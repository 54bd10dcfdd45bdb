#pragma once
// The pixel reconstruction filter a pbrt-v3 scene names (`PixelFilter`): box, triangle,
// gaussian, mitchell and sinc with pbrt-v3's parameters and defaults, evaluated (the film's
// splatting, render/film.h) or sampled. Sampling is filter importance sampling (as pbrt-v4
// does it): each sample's offset from the pixel's centre is drawn in proportion to |f| and
// carries the weight sign(f). The filters are separable, f(x, y) = f(x) f(y), so each axis
// is sampled on its own.
#include <optional>
#include <string>
#include <vector>

#include "viscache/util/math.h"

namespace viscache {

/// pbrt-v3's filter types.
enum class FilterType { kBox, kTriangle, kGaussian, kMitchell, kSinc };

/// A filter and its parameters, named as in pbrt-v3's files.
struct PixelFilterDesc {
    FilterType type = FilterType::kBox;
    Vec2 radius{0.5f, 0.5f};  ///< pbrt-v3's "xwidth" and "ywidth": half-widths in pixels
    float alpha = 2.0f;       ///< gaussian: falloff exp(-alpha d^2)
    float b = 1.0f / 3.0f;    ///< mitchell: B
    float c = 1.0f / 3.0f;    ///< mitchell: C
    float tau = 3.0f;         ///< sinc: lobes of the Lanczos window
};

/// pbrt-v3's defaults for `type`: radius 0.5 for box, 2 for triangle, gaussian and mitchell,
/// 4 for sinc; alpha 2, B = C = 1/3, tau 3.
PixelFilterDesc defaultFilter(FilterType type);
/// "box", "triangle", "gaussian", "mitchell", "sinc" (nullopt for anything else).
std::optional<FilterType> parseFilterType(const std::string& name);
std::string toString(FilterType type);

/// Throws Error for parameters no filter can have: a width that is not positive and finite,
/// a gaussian's alpha or a sinc's tau that is not positive.
void checkFilter(const PixelFilterDesc& desc);

/// A filter ready to evaluate and sample.
class PixelFilter {
public:
    /// Throws Error where checkFilter does.
    explicit PixelFilter(const PixelFilterDesc& desc = {});

    /// f(p) for an offset p from the pixel's centre (0 outside the radius).
    float evaluate(Vec2 p) const { return evaluate1D(p.x, 0) * evaluate1D(p.y, 1); }
    /// f along one axis (0: x, 1: y) at offset x from the centre: evaluate is the product of
    /// the two, which the film's splatting works out once per sample and column or row.
    float evaluate1D(float x, int axis) const;

    /// A sample offset from the pixel's centre and its weight, from u in [0,1)^2.
    struct Sample {
        Vec2 offset;
        float weight;  ///< +1 or -1 (filters with negative lobes: mitchell, sinc)
    };
    /// Draws an offset with density proportional to |f| (box and triangle exactly, the
    /// others piecewise constant over kCellsPerPixel cells per pixel of radius, at most
    /// kMostCells).
    Sample sample(Vec2 u) const;

    const PixelFilterDesc& desc() const { return m_desc; }
    /// Cells per pixel of radius of the tabulated axes (pbrt-v4 uses 32).
    static constexpr int kCellsPerPixel = 64;
    /// Most cells of a tabulated axis (wider filters get fewer per pixel).
    static constexpr int kMostCells = 4096;

private:
    /// One axis's offset (weight sign into *sign) from u.
    float sampleAxis(float u, int axis, float* sign) const;

    /// A tabulated axis: the CDF of |f| over cells spanning [-radius, radius].
    struct Table {
        std::vector<float> cdf;   // cells + 1 entries, cdf[0] = 0, cdf.back() = 1
        std::vector<float> sign;  // of f at each cell's centre
    };
    PixelFilterDesc m_desc;
    Table m_tables[2];
    // The Gaussian's value at each axis's radius, which it subtracts: the film evaluates the
    // filter a few dozen times per pixel and pass, and this exponential is half of its cost.
    float m_gaussianEdge[2] = {0.0f, 0.0f};
};

}  // namespace viscache
