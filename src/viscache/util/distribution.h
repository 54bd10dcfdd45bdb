#pragma once
// Piecewise-constant 1D and 2D distributions for importance sampling (pbrt-v3 13.3 and
// 13.6.7): light selection, triangles by area, environment maps by luminance.

#include <cstddef>
#include <vector>

#include "viscache/util/math.h"

namespace viscache {

/// Piecewise-constant density on [0, 1) proportional to n non-negative function values.
/// Negative and NaN values count as 0. An all-zero function (or an empty one) is sampled
/// uniformly, so callers never see a NaN; its integral() stays 0 so callers can tell.
class Distribution1D {
public:
    /// Builds the distribution of `n` values `f` (n = 0 behaves like one zero value).
    Distribution1D(const float* f, size_t n);
    explicit Distribution1D(const std::vector<float>& f) : Distribution1D(f.data(), f.size()) {}

    /// Up to this many pieces a sample's piece is counted, not searched for (the same piece).
    static constexpr size_t kCountedPieces = 16;
    /// Number of pieces.
    size_t count() const { return m_func.size(); }
    /// Integral of the (clamped) function over [0, 1): the mean of the values.
    float integral() const { return m_funcInt; }
    /// The clamped function value of piece `i`.
    float func(size_t i) const { return m_func[i]; }

    /// Samples x in [0, 1) with density pdf(x); `pdf` (may be null) receives the density and
    /// `offset` (may be null) the piece that holds x.
    float sampleContinuous(float u, float* pdf, size_t* offset = nullptr) const;
    /// Samples piece i with probability discretePmf(i); `pmf` (may be null) receives it and
    /// `uRemapped` (may be null) the position of u within the piece, again uniform in [0, 1).
    size_t sampleDiscrete(float u, float* pmf = nullptr, float* uRemapped = nullptr) const;
    /// Probability that sampleDiscrete returns piece `i` (0 outside the range).
    float discretePmf(size_t i) const;
    /// Density of sampleContinuous at x (0 outside [0, 1)).
    float pdf(float x) const;

private:
    size_t findPiece(float u) const;
    /// Function value used for sampling: the function, or 1 everywhere when it is all zero.
    float weight(size_t i) const { return m_uniform ? 1.0f : m_func[i]; }
    float weightIntegral() const { return m_uniform ? 1.0f : m_funcInt; }

    std::vector<float> m_func;
    std::vector<float> m_cdf;  ///< n + 1 entries, m_cdf[0] = 0, m_cdf[n] = 1
    float m_funcInt = 0;
    bool m_uniform = false;  ///< the function integrates to 0: sample uniformly
};

/// Piecewise-constant density on [0, 1)^2 from an nu x nv grid (row-major, f[v * nu + u]):
/// a marginal distribution over rows v and one conditional distribution per row.
class Distribution2D {
public:
    /// Builds it from `nu * nv` values; all-zero rows are never chosen, an all-zero grid is
    /// sampled uniformly.
    Distribution2D(const float* f, size_t nu, size_t nv);

    /// Samples (x, y) in [0, 1)^2; `pdf` (may be null) receives the density with respect to area
    /// on the unit square.
    Vec2 sampleContinuous(Vec2 u, float* pdf) const;
    /// Density of sampleContinuous at `p`.
    float pdf(Vec2 p) const;
    /// Integral of the function over the unit square (the mean of the values).
    float integral() const { return m_marginal.integral(); }

private:
    std::vector<Distribution1D> m_conditional;  ///< one per row v
    Distribution1D m_marginal;                  ///< over rows, from the rows' integrals
};

}  // namespace viscache
