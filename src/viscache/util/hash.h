#pragma once
// Integer hashing for seeds and random bits: the splitmix64 finaliser, seed mixing, and
// 32 random bits as a float in [0, 1). Shared by the PCG32 streams (rng.h) and the
// low-discrepancy sequences (sample_sequence), which randomise per pixel and dimension.

#include <algorithm>
#include <cstdint>

#include "viscache/util/math.h"

namespace viscache {

/// The splitmix64 step: z advanced by the golden-ratio increment, then finalised.
inline uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// Mixes several integers into one well-distributed 64-bit seed.
inline uint64_t hashSeed(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
    return mix64(a ^ mix64(b ^ mix64(c)));
}

/// A float in [0, 1) from the top 24 of 32 random bits.
inline float unitFloat(uint32_t bits) {
    return std::min(float(bits >> 8) * 0x1p-24f, kOneMinusEpsilon);
}

}  // namespace viscache
