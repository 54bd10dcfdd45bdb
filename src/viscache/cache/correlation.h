#pragma once
// Visibility correlation rho of SPEC 5 (paper 3.2): how often a record and its neighbours see
// the same surface points.

#include <cstdint>
#include <vector>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Fraction of the agreement tolerance tau relative to the distance |x - p| (SPEC 5).
inline constexpr float kCorrelationTolerance = 0.05f;

/// Estimates rho with a fixed set of stratified hemisphere directions, the same in every
/// record's local frame (so each direction's texel is computed once). A direction of a
/// agrees when b sees the point x that a sees (|x - x'| < tau, SPEC 5) from the same side of
/// the surface at x (checked with the texel's stored normal), or when both see nothing.
class CorrelationEstimator {
public:
    /// `directions` = D (rounded down to a square number of strata), for maps of `layout`.
    explicit CorrelationEstimator(const MapLayout& layout, int directions = 1024);

    /// Fraction of the directions of record `a` along which record `b` sees the same point.
    float agreement(const VisibilityCache& cache, uint32_t a, uint32_t b) const;
    /// rho of record `slot`: the mean agreement with its live neighbours (0 without any: an
    /// isolated record stands for a poorly covered region).
    float correlation(const VisibilityCache& cache, uint32_t slot) const;

    size_t directionCount() const { return m_directions.size(); }

private:
    std::vector<Vec3> m_directions;  // local, uniform over the hemisphere, stratified
    std::vector<uint32_t> m_texels;  // packed texel of each direction
    int m_resolution;
};

}  // namespace viscache
