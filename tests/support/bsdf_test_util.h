#pragma once
// Statistical helpers for BSDF tests: stratified integration over the sphere, Monte Carlo
// estimates from a material's own sampler, and a chi-square test of sampler against pdf.

#include <functional>
#include <vector>

#include "viscache/scene/material.h"

namespace viscache::test {

/// An estimate with its standard error.
struct Estimate {
    double mean = 0;
    double stderror = 0;
};

/// Integral of g over the unit sphere: `repeats` independent jittered-stratified estimates
/// on an nz x nphi grid of (cos theta, phi) (uniform area measure, dw = dz dphi); the
/// standard error comes from the spread of the repeats, so tolerances derived from it are
/// honest about peaked integrands.
Estimate integrateSphere(const std::function<double(Vec3)>& g, int nz, int nphi,
                         int repeats = 4, uint64_t seed = 1);

/// Monte Carlo statistics of material->sample at (uv, wo) over n samples.
struct SampleStats {
    Estimate smoothAlbedo;  ///< mean of f |cos| / pdf over non-delta samples (0 for others)
    Estimate totalAlbedo;   ///< mean of f |cos| / pdf over all samples
    int failures = 0;       ///< samples with f or pdf inconsistent with eval()/pdf()
    int nonFinite = 0;      ///< NaN or infinite values
};
SampleStats sampleStats(const Material& m, Vec2 uv, Vec3 wo, int n, uint64_t seed = 7);

/// p-value of Pearson's chi-square test (support/chi_square.h) of m.sample's directions against
/// m.pdf on a (cos theta, phi) grid of the sphere (non-delta samples only); bins expected
/// below 5 are pooled. Returns 1 when there is nothing to test, 0 when more than 20 samples
/// land where the pdf is 0.
double chiSquarePValue(const Material& m, Vec2 uv, Vec3 wo, int nz = 20, int nphi = 40,
                       int samples = 400000, uint64_t seed = 11);

/// Unit direction with cos(theta) = cosTheta at azimuth phi.
Vec3 direction(float cosTheta, float phi);

}  // namespace viscache::test
