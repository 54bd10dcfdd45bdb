#include "viscache/util/sampling.h"

#include <gtest/gtest.h>

#include <functional>

#include "support/chi_square.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

constexpr int kSamples = 200000;
constexpr double kAlpha = 1e-3;
// Equal-solid-angle bins over the sphere: kCosBins in cos(theta) (a boundary at every
// multiple of 0.05, so the hemisphere's and the 0.8-cone's edges fall on bin edges) times
// kPhiBins in phi.
constexpr int kCosBins = 40, kPhiBins = 20;

using Warp = std::function<Vec3(Vec2)>;
using Pdf = std::function<float(Vec3)>;

int binOf(Vec3 w) {
    int c = clamp(int((w.z + 1.0f) * 0.5f * kCosBins), 0, kCosBins - 1);
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    int p = clamp(int(phi * kInv2Pi * kPhiBins), 0, kPhiBins - 1);
    return c * kPhiBins + p;
}

/// Integral of `pdf` over each bin by a midpoint rule on 8 x 8 sub-cells.
std::vector<double> binIntegrals(const Pdf& pdf) {
    std::vector<double> out(kCosBins * kPhiBins, 0);
    const int sub = 8;
    double cellOmega = 4 * kPi / double(kCosBins * kPhiBins * sub * sub);
    for (int c = 0; c < kCosBins * sub; ++c) {
        float z = -1.0f + 2.0f * (c + 0.5f) / float(kCosBins * sub);
        float r = safeSqrt(1 - z * z);
        for (int p = 0; p < kPhiBins * sub; ++p) {
            float phi = 2 * kPi * (p + 0.5f) / float(kPhiBins * sub);
            Vec3 w(r * std::cos(phi), r * std::sin(phi), z);
            out[(c / sub) * kPhiBins + p / sub] += pdf(w) * cellOmega;
        }
    }
    return out;
}

/// Checks that `warp` produces unit vectors distributed as `pdf` and that pdf integrates to 1.
void checkWarp(const Warp& warp, const Pdf& pdf, uint64_t seed) {
    auto integrals = binIntegrals(pdf);
    double total = 0;
    for (double v : integrals) total += v;
    EXPECT_NEAR(total, 1.0, 2e-3) << "pdf does not integrate to 1 over the sphere";
    std::vector<double> observed(integrals.size(), 0), expected(integrals.size(), 0);
    Rng rng(seed);
    for (int i = 0; i < kSamples; ++i) {
        Vec3 w = warp(rng.next2D());
        ASSERT_NEAR(length(w), 1.0f, 1e-4f);
        observed[binOf(w)] += 1;
    }
    for (size_t b = 0; b < integrals.size(); ++b) expected[b] = integrals[b] * kSamples;
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0) << "samples where the pdf is 0";
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic << ", dof = " << r.dof;
}

TEST(Sampling, UniformSphere) {
    checkWarp(sampleUniformSphere, [](Vec3) { return uniformSpherePdf(); }, 1);
}

TEST(Sampling, UniformHemisphere) {
    checkWarp(sampleUniformHemisphere,
              [](Vec3 w) { return w.z >= 0 ? uniformHemispherePdf() : 0.0f; }, 2);
}

TEST(Sampling, CosineHemisphere) {
    checkWarp(sampleCosineHemisphere, [](Vec3 w) { return cosineHemispherePdf(w.z); }, 3);
}

TEST(Sampling, UniformCone) {
    const float cosMax = 0.8f;
    checkWarp([&](Vec2 u) { return sampleUniformCone(u, cosMax); },
              [&](Vec3 w) { return w.z >= cosMax ? uniformConePdf(cosMax) : 0.0f; }, 4);
}

TEST(Sampling, ConcentricDiskIsUniform) {
    // Uniform on the disk <=> r^2 and phi uniform: equal-area bins in (r^2, phi).
    const int nr = 10, np = 16;
    std::vector<double> observed(nr * np, 0), expected(nr * np, kSamples / double(nr * np));
    Rng rng(5);
    for (int i = 0; i < kSamples; ++i) {
        Vec2 d = sampleConcentricDisk(rng.next2D());
        float r2 = d.x * d.x + d.y * d.y;
        ASSERT_LE(r2, 1.0f + 1e-5f);
        float phi = std::atan2(d.y, d.x);
        if (phi < 0) phi += 2 * kPi;
        int a = clamp(int(r2 * nr), 0, nr - 1), b = clamp(int(phi * kInv2Pi * np), 0, np - 1);
        observed[a * np + b] += 1;
    }
    auto r = test::chiSquare(observed, expected);
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic;
    EXPECT_FLOAT_EQ(concentricDiskPdf() * kPi, 1.0f);
    Vec2 c = sampleConcentricDisk(Vec2(0.5f, 0.5f));
    EXPECT_EQ(c.x, 0.0f);
    EXPECT_EQ(c.y, 0.0f);
}

TEST(Sampling, UniformTriangleBarycentrics) {
    // (b0, b1) uniform over the triangle b0 + b1 <= 1: grid cells below the diagonal hold
    // area 1/n^2, cells on it half of that.
    const int n = 16;
    std::vector<double> observed(n * n, 0), expected(n * n, 0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double area = i + j + 2 <= n ? 1.0 : (i + j + 1 == n ? 0.5 : 0.0);
            expected[i * n + j] = kSamples * area / (0.5 * n * n);
        }
    Rng rng(6);
    for (int k = 0; k < kSamples; ++k) {
        Vec2 b = sampleUniformTriangle(rng.next2D());
        ASSERT_GE(b.x, 0.0f);
        ASSERT_GE(b.y, 0.0f);
        ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
        observed[clamp(int(b.x * n), 0, n - 1) * n + clamp(int(b.y * n), 0, n - 1)] += 1;
    }
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0);
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic;
    EXPECT_FLOAT_EQ(uniformTrianglePdf(0.25f), 4.0f);
    EXPECT_EQ(uniformTrianglePdf(0.0f), 0.0f);
}

TEST(Sampling, PowerHeuristic) {
    EXPECT_FLOAT_EQ(powerHeuristic(1, 1.0f, 1, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(powerHeuristic(1, 2.0f, 1, 1.0f), 0.8f);
    EXPECT_FLOAT_EQ(powerHeuristic(1, 2.0f, 1, 1.0f) + powerHeuristic(1, 1.0f, 1, 2.0f), 1.0f);
    EXPECT_FLOAT_EQ(powerHeuristic(2, 1.0f, 1, 1.0f), 0.8f);
    EXPECT_EQ(powerHeuristic(1, 1.0f, 1, 0.0f), 1.0f);
    EXPECT_EQ(powerHeuristic(1, 0.0f, 1, 1.0f), 0.0f);
    EXPECT_EQ(powerHeuristic(1, 0.0f, 1, 0.0f), 0.0f);
    EXPECT_EQ(powerHeuristic(1, kInfinity, 1, 1.0f), 1.0f);
    EXPECT_FLOAT_EQ(powerHeuristic(1, 1e30f, 1, 1e30f), 0.5f);  // f * f would overflow
    EXPECT_EQ(powerHeuristic(1, 1.0f, 1, kInfinity), 0.0f);
}

}  // namespace
}  // namespace viscache
