// The low-discrepancy sequences against their defining properties: nets, strata, and
// integration error below independent random numbers' at equal count.
#include "viscache/util/sample_sequence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "viscache/scene/sampler.h"
#include "viscache/util/hash.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

SequenceState state(SequenceKind kind, uint64_t seed, uint32_t dim) {
    SequenceState s;
    s.kind = kind;
    s.seed = seed;
    s.dim = dim;
    return s;
}

TEST(SampleSequence, SobolPairsAreZeroTwoNets) {
    // The first 2^k points of a scrambled (0, 2)-sequence put exactly one point in every
    // elementary interval of area 2^-k, for every split of k bits between x and y.
    const int k = 6, n = 1 << k;
    for (uint64_t seed : {1u, 2u, 3u})
        for (uint32_t dim : {0u, 5u, 17u}) {
            std::vector<Vec2> points;
            for (int i = 0; i < n; ++i) {
                SequenceState s = state(SequenceKind::kSobol, seed, dim);
                s.index = uint32_t(i);
                points.push_back(sequence2D(s));
            }
            for (int bx = 0; bx <= k; ++bx) {
                const int nx = 1 << bx, ny = 1 << (k - bx);
                std::set<int> cells;
                for (Vec2 p : points) cells.insert(int(p.x * nx) * ny + int(p.y * ny));
                EXPECT_EQ(int(cells.size()), n)
                    << "seed " << seed << " dim " << dim << " " << nx << "x" << ny;
            }
        }
}

// The scrambled Sobol values are the construction in sample_sequence.h written out plainly,
// a bit at a time (Burley 2020's nested uniform scramble of the index, then a digital shift
// of each dimension), so that faster code can only ever change how they are computed, and
// images stay the same from one version to the next.
TEST(SampleSequence, SobolIsItsConstructionWrittenOutBitByBit) {
    auto reverse = [](uint32_t v) {
        uint32_t r = 0;
        for (int b = 0; b < 32; ++b) r |= ((v >> b) & 1u) << (31 - b);
        return r;
    };
    // The hash itself is the library's: what faster code changes is around it.
    auto shuffle = [&](uint32_t i, uint32_t seed) {
        return reverse(detail::laineKarras(reverse(i), seed));
    };
    auto sobol1 = [](uint32_t i) {  // direction numbers of the polynomial x + 1
        uint32_t v = 1u << 31, x = 0;
        for (int j = 0; j < 32; ++j, v ^= v >> 1)
            if (i & (1u << j)) x ^= v;
        return x;
    };
    auto seeds = [](uint64_t seed, uint32_t dim) {
        const uint64_t z = mix64(seed + uint64_t(dim) * 0x9e3779b97f4a7c15ull);
        return std::pair<uint32_t, uint32_t>(uint32_t(z >> 32), uint32_t(z));
    };
    Rng rng(23);
    for (int n = 0; n < 20000; ++n) {
        SequenceState s = state(SequenceKind::kSobol, rng.nextUint() | uint64_t(n) << 32,
                                uint32_t(n % 24));
        s.index = n % 3 ? rng.nextUint() : uint32_t(n);
        const auto [shuffleSeed, scramble] = seeds(s.seed, s.dim);
        const uint32_t index = shuffle(s.index, shuffleSeed);
        ASSERT_EQ(sequence1D(s), unitFloat(reverse(index) ^ scramble)) << n;
        const Vec2 v = sequence2D(s);
        ASSERT_EQ(v.x, unitFloat(reverse(index) ^ scramble)) << n;
        ASSERT_EQ(v.y, unitFloat(sobol1(index) ^ seeds(s.seed, s.dim + 1).second)) << n;
    }
}

TEST(SampleSequence, StratifiedVisitsEveryStratumOncePerRound) {
    SequenceState s = state(SequenceKind::kStratified, 9, 3);
    s.xStrata = 4;
    s.yStrata = 3;
    for (uint32_t round = 0; round < 3; ++round) {
        std::set<int> strata1D, strata2D;
        for (uint32_t j = 0; j < 12; ++j) {
            s.index = round * 12 + j;
            strata1D.insert(int(sequence1D(s) * 12));
            const Vec2 p = sequence2D(s);
            strata2D.insert(int(p.x * 4) * 3 + int(p.y * 3));
        }
        EXPECT_EQ(strata1D.size(), 12u) << round;
        EXPECT_EQ(strata2D.size(), 12u) << round;
    }
}

TEST(SampleSequence, HaltonKeepsItsStrataWhenScrambled) {
    // The first b^k indices of a base-b radical inverse fall one in each interval of width
    // b^-k; a digit scramble that permutes every position alike, leading zeros included, keeps
    // that. Dimension 0 is base 2, 1 base 3, 23 base 89.
    for (uint64_t seed : {4u, 5u})
        for (auto [dim, base, count] :
             {std::tuple{0u, 2, 64}, std::tuple{1u, 3, 81}, std::tuple{23u, 89, 89}}) {
            std::set<int> strata;
            for (int i = 0; i < count; ++i) {
                SequenceState s = state(SequenceKind::kHalton, seed, dim);
                s.index = uint32_t(i);
                strata.insert(int(sequence1D(s) * count));
            }
            EXPECT_EQ(int(strata.size()), count) << "dim " << dim << " base " << base;
        }
}

TEST(SampleSequence, PermutationElementIsAPermutation) {
    for (uint32_t n : {1u, 2u, 3u, 7u, 16u, 100u, 1000u})
        for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
            std::set<uint32_t> seen;
            for (uint32_t i = 0; i < n; ++i) seen.insert(permutationElement(i, n, seed));
            EXPECT_EQ(seen.size(), n);
            EXPECT_LT(*seen.rbegin(), n);
        }
}

/// RMS error over many pixels of the n-point estimate of a smooth integrand's integral, with
/// the points of dimension pair (dim, dim + 1) of `kind` (kIndependent: PCG32).
double integrationError(SequenceKind kind, int n, uint32_t dim) {
    auto f = [](Vec2 p) { return std::exp(p.x) * (1.0 + std::sin(3.0 * p.y)); };
    const double exact = (std::exp(1.0) - 1.0) * (1.0 + (1.0 - std::cos(3.0)) / 3.0);
    double sum2 = 0;
    const int pixels = 400;
    for (int pixel = 0; pixel < pixels; ++pixel) {
        double estimate = 0;
        for (int i = 0; i < n; ++i) {
            SequenceState s = state(kind, hashSeed(pixel, 77), dim);
            s.index = uint32_t(i);
            s.xStrata = 8;
            s.yStrata = 8;
            Rng rng(hashSeed(pixel, i));
            estimate += f(kind == SequenceKind::kIndependent ? rng.next2D() : sequence2D(s));
        }
        sum2 += std::pow(estimate / n - exact, 2);
    }
    return std::sqrt(sum2 / pixels);
}

TEST(SampleSequence, EachKindIntegratesBetterThanRandomNumbers) {
    // 64 points: every low-discrepancy kind beats independent points clearly, at the first
    // dimensions and deep in a path.
    for (uint32_t dim : {0u, 12u}) {
        const double random = integrationError(SequenceKind::kIndependent, 64, dim);
        EXPECT_LT(integrationError(SequenceKind::kSobol, 64, dim), 0.2 * random) << dim;
        EXPECT_LT(integrationError(SequenceKind::kHalton, 64, dim), 0.5 * random) << dim;
        EXPECT_LT(integrationError(SequenceKind::kStratified, 64, dim), 0.5 * random) << dim;
    }
}

TEST(Sampler, RandomIsThePcgStreamOfEarlierRenders) {
    SamplerDesc random{SamplerType::kRandom, "random"};
    Rng a = pixelStream(random, 5, 123, 7), b(hashSeed(5, 123, 7));
    for (int k = 0; k < 100; ++k) ASSERT_EQ(a.nextFloat(), b.nextFloat());
}

TEST(Sampler, PbrtNamesAndAnUnknownOne) {
    EXPECT_EQ(parseSamplerType("02sequence"), SamplerType::kSobol);
    EXPECT_EQ(parseSamplerType("lowdiscrepancy"), SamplerType::kSobol);
    EXPECT_EQ(parseSamplerType("maxmindist"), SamplerType::kSobol);
    EXPECT_EQ(parseSamplerType("stratified"), SamplerType::kStratified);
    EXPECT_EQ(parseSamplerType("halton"), SamplerType::kHalton);
    EXPECT_EQ(parseSamplerType("random"), SamplerType::kRandom);
    EXPECT_FALSE(parseSamplerType("metropolis"));
}

}  // namespace
}  // namespace viscache
