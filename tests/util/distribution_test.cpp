#include "viscache/util/distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/chi_square.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

// Samples per chi-square test and the significance level: seeds are fixed, so a failure is a
// real mismatch, not bad luck; 1e-3 still leaves room for reseeding without flakes.
constexpr int kSamples = 200000;
constexpr double kAlpha = 1e-3;

std::vector<float> testFunction() {
    // Zeros at both ends and in the middle, a spike and a small value: the cases that break
    // cdf searches.
    return {0, 0, 1, 3, 0, 0.5f, 8, 0.01f, 2, 0, 0};
}

TEST(Distribution1D, PmfSumsToOneAndPdfIntegratesToOne) {
    Distribution1D d(testFunction());
    double pmfSum = 0, pdfInt = 0;
    for (size_t i = 0; i < d.count(); ++i) {
        pmfSum += d.discretePmf(i);
        pdfInt += d.pdf((float(i) + 0.5f) / float(d.count())) / double(d.count());
    }
    EXPECT_NEAR(pmfSum, 1.0, 1e-6);
    EXPECT_NEAR(pdfInt, 1.0, 1e-6);
    EXPECT_NEAR(d.integral(), 14.51 / 11.0, 1e-6);
    EXPECT_EQ(d.pdf(-0.1f), 0.0f);
    EXPECT_EQ(d.pdf(1.0f), 0.0f);
}

TEST(Distribution1D, DiscreteSamplesMatchFunction) {
    std::vector<float> f = testFunction();
    Distribution1D d(f);
    std::vector<double> observed(f.size(), 0), expected(f.size(), 0);
    Rng rng(1);
    for (int i = 0; i < kSamples; ++i) {
        float pmf = 0;
        size_t k = d.sampleDiscrete(rng.nextFloat(), &pmf);
        ASSERT_LT(k, f.size());
        ASSERT_FLOAT_EQ(pmf, d.discretePmf(k));
        observed[k] += 1;
    }
    for (size_t k = 0; k < f.size(); ++k) expected[k] = kSamples * d.discretePmf(k);
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0) << "a zero-valued piece was sampled";
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic << ", dof = " << r.dof;
}

TEST(Distribution1D, ContinuousSamplesMatchPdf) {
    std::vector<float> f = testFunction();
    Distribution1D d(f);
    // Four histogram bins per piece: also checks that x is uniform within its piece.
    const size_t bins = 4 * f.size();
    std::vector<double> observed(bins, 0), expected(bins, 0);
    Rng rng(2);
    for (int i = 0; i < kSamples; ++i) {
        float pdf = 0;
        size_t offset = 0;
        float x = d.sampleContinuous(rng.nextFloat(), &pdf, &offset);
        ASSERT_GE(x, 0.0f);
        ASSERT_LT(x, 1.0f);
        ASSERT_GT(pdf, 0.0f);
        ASSERT_FLOAT_EQ(pdf, f[offset] / d.integral());
        observed[std::min(size_t(x * bins), bins - 1)] += 1;
    }
    for (size_t b = 0; b < bins; ++b)
        expected[b] = kSamples * d.pdf((float(b) + 0.5f) / float(bins)) / double(bins);
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0);
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic << ", dof = " << r.dof;
}

TEST(Distribution1D, RemappedSampleIsUniform) {
    Distribution1D d(testFunction());
    const size_t bins = 20;
    std::vector<double> observed(bins, 0), expected(bins, kSamples / double(bins));
    Rng rng(3);
    for (int i = 0; i < kSamples; ++i) {
        float ur = -1;
        d.sampleDiscrete(rng.nextFloat(), nullptr, &ur);
        ASSERT_GE(ur, 0.0f);
        ASSERT_LT(ur, 1.0f);
        observed[size_t(ur * bins)] += 1;
    }
    auto r = test::chiSquare(observed, expected);
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic;
}

TEST(Distribution1D, ExtremeUNeverPicksZeroPieces) {
    Distribution1D d(testFunction());
    for (float u : {0.0f, 1e-9f, 0.5f, 0.99999994f}) {
        size_t k = d.sampleDiscrete(u);
        EXPECT_GT(d.func(k), 0.0f) << "u = " << u;
        float pdf = 0;
        float x = d.sampleContinuous(u, &pdf);
        EXPECT_GT(pdf, 0.0f) << "u = " << u;
        EXPECT_LT(x, 1.0f);
    }
}

TEST(Distribution1D, SmallAndLargeDistributionsPickTheSamePieces) {
    // Few pieces are found by counting, many by binary search: a distribution of the same
    // values repeated past kCountedPieces must pick piece i where the short one picks i,
    // for every u (its cdf entries and their neighbours, the ends, NaN), zeros included.
    const std::vector<float> small = testFunction();
    ASSERT_LE(small.size(), Distribution1D::kCountedPieces);
    std::vector<float> large = small;  // small, then zeros: the same cdf over the first part
    large.resize(4 * Distribution1D::kCountedPieces, 0.0f);
    const Distribution1D a(small), b(large);
    std::vector<float> us = {0.0f, kOneMinusEpsilon, 1.0f, -1.0f, 2.0f, std::nanf("")};
    double total = 0.0, sum = 0.0;
    for (float f : small) total += f;
    for (float f : small) {  // each cdf entry, as the constructor computes it, and around it
        sum += f;
        const float c = float(sum / total);
        us.insert(us.end(), {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)});
    }
    Rng rng(8);
    for (int i = 0; i < 1000; ++i) us.push_back(rng.nextFloat());
    for (float u : us) {
        const size_t pa = a.sampleDiscrete(u, nullptr);
        const size_t pb = b.sampleDiscrete(u, nullptr);
        EXPECT_EQ(pa, std::min(pb, small.size() - 1)) << "u = " << u;
        if (u >= 0.0f && u < 1.0f) {
            EXPECT_GT(small[pa], 0.0f) << "u = " << u;
        }
    }
}

TEST(Distribution1D, AllZeroFallsBackToUniform) {
    std::vector<float> zeros(5, 0.0f);
    Distribution1D d(zeros);
    EXPECT_EQ(d.integral(), 0.0f);
    for (size_t i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(d.discretePmf(i), 0.2f);
    float pdf = 0;
    float x = d.sampleContinuous(0.7f, &pdf);
    EXPECT_FLOAT_EQ(pdf, 1.0f);
    EXPECT_NEAR(x, 0.7f, 1e-6);
    EXPECT_EQ(d.sampleDiscrete(0.7f), 3u);

    Distribution1D empty(nullptr, 0);
    EXPECT_EQ(empty.count(), 1u);
    EXPECT_FLOAT_EQ(empty.discretePmf(0), 1.0f);
}

TEST(Distribution1D, NegativeAndNanValuesCountAsZero) {
    std::vector<float> f = {-1.0f, std::nanf(""), 2.0f, 2.0f};
    Distribution1D d(f);
    EXPECT_EQ(d.discretePmf(0), 0.0f);
    EXPECT_EQ(d.discretePmf(1), 0.0f);
    EXPECT_FLOAT_EQ(d.discretePmf(2), 0.5f);
    EXPECT_FLOAT_EQ(d.integral(), 1.0f);
}

TEST(Distribution1D, LongFunctionKeepsLastPieces) {
    // A float running sum over 2^24 ones would stall; the cdf must still reach the end.
    std::vector<float> f(1 << 22, 1.0f);
    Distribution1D d(f);
    EXPECT_NEAR(d.discretePmf(f.size() - 1), 1.0 / double(f.size()), 1e-12);
    EXPECT_EQ(d.sampleDiscrete(0.99999994f), f.size() - 1);
    EXPECT_EQ(d.sampleDiscrete(0.5f), f.size() / 2);
}

std::vector<float> testGrid(size_t nu, size_t nv) {
    std::vector<float> g(nu * nv);
    Rng rng(7);
    for (size_t v = 0; v < nv; ++v)
        for (size_t u = 0; u < nu; ++u) g[v * nu + u] = v == 2 ? 0.0f : rng.nextFloat() * (1 + u);
    g[5] = 0;  // a single zero cell in a non-zero row
    return g;
}

TEST(Distribution2D, PdfIntegratesToOne) {
    const size_t nu = 7, nv = 5;
    auto g = testGrid(nu, nv);
    Distribution2D d(g.data(), nu, nv);
    double sum = 0;
    for (size_t v = 0; v < nv; ++v)
        for (size_t u = 0; u < nu; ++u)
            sum += d.pdf(Vec2((u + 0.5f) / nu, (v + 0.5f) / nv)) / double(nu * nv);
    EXPECT_NEAR(sum, 1.0, 1e-5);
    double mean = 0;
    for (float x : g) mean += x;
    EXPECT_NEAR(d.integral(), mean / g.size(), 1e-5);
}

TEST(Distribution2D, SamplesMatchFunction) {
    const size_t nu = 7, nv = 5;
    auto g = testGrid(nu, nv);
    Distribution2D d(g.data(), nu, nv);
    // Two histogram bins per cell and axis: checks the within-cell uniformity too.
    const size_t bu = 2 * nu, bv = 2 * nv;
    std::vector<double> observed(bu * bv, 0), expected(bu * bv, 0);
    Rng rng(8);
    for (int i = 0; i < kSamples; ++i) {
        float pdf = 0;
        Vec2 p = d.sampleContinuous(rng.next2D(), &pdf);
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        ASSERT_GE(p.y, 0.0f);
        ASSERT_LT(p.y, 1.0f);
        ASSERT_NEAR(pdf, d.pdf(p), 1e-4f * pdf);
        observed[size_t(p.y * bv) * bu + size_t(p.x * bu)] += 1;
    }
    for (size_t v = 0; v < bv; ++v)
        for (size_t u = 0; u < bu; ++u)
            expected[v * bu + u] =
                kSamples * d.pdf(Vec2((u + 0.5f) / bu, (v + 0.5f) / bv)) / double(bu * bv);
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0) << "a zero cell was sampled";
    EXPECT_GT(r.pValue, kAlpha) << "chi2 = " << r.statistic << ", dof = " << r.dof;
}

TEST(Distribution2D, AllZeroFallsBackToUniform) {
    std::vector<float> zeros(12, 0.0f);
    Distribution2D d(zeros.data(), 4, 3);
    float pdf = 0;
    Vec2 p = d.sampleContinuous(Vec2(0.3f, 0.6f), &pdf);
    EXPECT_FLOAT_EQ(pdf, 1.0f);
    EXPECT_NEAR(p.x, 0.3f, 1e-6);
    EXPECT_NEAR(p.y, 0.6f, 1e-6);
    EXPECT_FLOAT_EQ(d.pdf(Vec2(0.9f, 0.1f)), 1.0f);
}

}  // namespace
}  // namespace viscache
