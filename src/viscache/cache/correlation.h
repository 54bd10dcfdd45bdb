#pragma once
// Visibility correlation rho of SPEC 5 (paper 3.2): how often a record and its neighbours see
// the same surface points.

#include <cstdint>
#include <vector>

#include "viscache/cache/visibility_cache.h"

namespace viscache {

/// Fraction of the agreement tolerance tau relative to the distance |x - p| (SPEC 5).
inline constexpr float kCorrelationTolerance = 0.05f;

/// What a record sees along an estimator's directions, in world space, as structure of
/// arrays padded to whole vectors: the point x (where t is finite), the normal of the face
/// there turned towards the record, the direction, and t (kInfinity where the record sees
/// nothing). Padding entries never agree (their face normal is zero).
struct SeenPoints {
    std::vector<float> x, y, z, nx, ny, nz, dx, dy, dz, t;
    size_t count = 0;  ///< directions, without the padding
};

namespace detail {
/// How many of the directions of `seen` (record a's) record `b` agrees along, as
/// CorrelationEstimator::agreement counts them, in vector lanes (correlation_lanes.cpp).
int agreeingDirections(const VisibilityCache& cache, uint32_t b, const SeenPoints& seen);
}  // namespace detail

/// Estimates rho with a fixed set of stratified hemisphere directions, the same in every
/// record's local frame (so each direction's texel is computed once). A direction of a
/// agrees when b sees the point x that a sees (|x - x'| < tau, SPEC 5) from the same side of
/// the surface at x (checked with the texel's stored normal), or when both see nothing.
class CorrelationEstimator {
public:
    /// `directions` = D (rounded down to a square number of strata), for maps of `layout`.
    explicit CorrelationEstimator(const MapLayout& layout, int directions = 1024);

    /// Fraction of the directions of record `a` along which record `b` sees the same point
    /// (one direction at a time: the reference that correlation() must count alike).
    float agreement(const VisibilityCache& cache, uint32_t a, uint32_t b) const;
    /// rho of record `slot`: the mean agreement with its live neighbours (0 without any: an
    /// isolated record stands for a poorly covered region). What the record sees is worked
    /// out once, and each neighbour's view of it compared in vector lanes.
    float correlation(const VisibilityCache& cache, uint32_t slot) const;
    /// What record `slot` sees along the directions.
    void see(const VisibilityCache& cache, uint32_t slot, SeenPoints* out) const;

    size_t directionCount() const { return m_directions.size(); }

private:
    std::vector<Vec3> m_directions;  // local, uniform over the hemisphere, stratified
    std::vector<uint32_t> m_texels;  // packed texel of each direction
    int m_resolution;
};

}  // namespace viscache
