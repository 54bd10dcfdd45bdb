#pragma once
// Low-discrepancy sample values for a pixel's progressive passes: sample `index` of the
// pixel, dimension `dim` of its path. Each kind is randomised per pixel and per dimension
// from `seed`, so pixels are independent and any prefix of passes is a valid estimate:
//  - kSobol: Sobol points in pairs of dimensions, each pair's index shuffled by a nested
//    uniform (Owen) scramble of its own (Burley 2020, "Practical Hash-based Owen Scrambling")
//    so that pairs are not correlated, and its values scrambled by a random digital shift,
//    which keeps the pair a (0, 2)-sequence (pbrt-v4's padded Sobol, without needing the
//    sample count);
//  - kHalton: the radical inverse of the index in the dimension's prime base, its digits
//    permuted per pixel, dimension and digit position (random digit scrambling);
//  - kStratified: jittered strata, `strata` per dimension (1D) or an x by y grid (2D), visited in
//    a random order per dimension and round of `strata` passes (pbrt-v3's stratified sampler,
//    progressively).

#include <cstdint>

#include "viscache/util/math.h"

namespace viscache {

/// Dimensions a sequence stream (Rng) draws from its sequence; later ones are PCG32's. They
/// cover the camera sample and the first bounces, where stratification pays; deeper
/// dimensions of a scrambled sequence integrate no better than random numbers, and each
/// costs hashing.
inline constexpr uint32_t kSequenceDimensions = 24;

enum class SequenceKind : uint8_t { kIndependent, kSobol, kHalton, kStratified };

/// Where a pixel's stream stands: the kind, the sample (pass) index, the next dimension.
struct SequenceState {
    SequenceKind kind = SequenceKind::kIndependent;
    bool jitter = true;  ///< kStratified: a random point in each stratum (else its centre)
    uint16_t xStrata = 1, yStrata = 1;  ///< kStratified: the 2D grid; 1D uses x * y strata
    uint32_t index = 0;
    uint32_t dim = 0;
    uint64_t seed = 0;
};

/// The value of dimension s.dim of sample s.index, in [0, 1).
float sequence1D(const SequenceState& s);
/// Dimensions s.dim and s.dim + 1 of sample s.index, in [0, 1)^2.
Vec2 sequence2D(const SequenceState& s);

namespace detail {
/// Burley's Laine-Karras style hash: flips each bit depending only on the bits below it, so
/// on bit-reversed values it is a nested uniform (Owen) scramble: kSobol shuffles an index i
/// to reverseBits(laineKarras(reverseBits(i), seed)).
uint32_t laineKarras(uint32_t x, uint32_t seed);
}  // namespace detail

/// Kensler's hashed permutation: element i of a random permutation of [0, n) chosen by `seed`.
uint32_t permutationElement(uint32_t i, uint32_t n, uint32_t seed);

}  // namespace viscache
