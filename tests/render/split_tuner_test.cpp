#include "viscache/render/split_tuner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace viscache {
namespace {

// A synthetic estimator of the form SplitTuner assumes, with known parts: pixel p's sample is
// mu + a + (1/N) sum_c b_c, a ~ N(0, (ka mu)^2) the prefix's noise and b_c ~ N(0, (kb mu)^2)
// each continuation's; a share of the paths ends before the split (no b at all). With
// prefix and continuation costs c0 and c1 the best count is sqrt(Vb c0 / (Va c1)).
TEST(SplitTuner, RecoversBothVariancesAndChoosesTheBestCount) {
    const int width = 16, height = 16, passes = 64;
    const double ka = 0.3, kb = 0.6, reach = 0.7, c0 = 3e-6, c1 = 1e-6;
    SplitTuner tuner(width, height);
    std::mt19937 gen(7);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform;
    double expectedVa = 0, expectedVb = 0;
    auto meanOf = [&](int p) { return 0.5 + double(p) / (width * height); };
    for (int p = 0; p < width * height; ++p) {
        const double mu = meanOf(p), weight = 1.0 / (mu * mu + 0.01);
        expectedVa += weight * (ka * mu) * (ka * mu);
        expectedVb += weight * reach * (kb * mu) * (kb * mu);
    }
    for (int pass = 0; pass < passes; ++pass) {
        const int n = tuner.count();
        for (int p = 0; p < width * height; ++p) {
            const double mu = meanOf(p);
            double x = mu + ka * mu * normal(gen);
            if (uniform(gen) >= reach) {
                tuner.addSample(p, float(x), 0.0f);
                continue;
            }
            double sum = 0, sumSq = 0;
            for (int c = 0; c < n; ++c) {
                const double t = kb * mu * normal(gen);  // N * T_c about its mean
                sum += t;
                sumSq += t * t;
            }
            x += sum / n;
            const double variance = n >= 2 ? (sumSq - sum * sum / n) / (n - 1) : 0.0;
            tuner.addSample(p, float(x), float(variance));
        }
        const size_t samples = size_t(width * height);
        tuner.addTime(c0 * double(samples), c1 * double(samples) * n, samples);
        tuner.update();
    }
    const SplitTuner::Estimates e = tuner.estimates();
    EXPECT_NEAR(e.prefixVariance, expectedVa, 0.1 * expectedVa);
    EXPECT_NEAR(e.tailVariance, expectedVb, 0.1 * expectedVb);
    EXPECT_NEAR(e.prefixCost, c0, 0.01 * c0);
    EXPECT_NEAR(e.tailCost, c1, 0.01 * c1);
    const double best = std::sqrt(expectedVb * c0 / (expectedVa * c1));  // 3.2
    EXPECT_NEAR(e.bestCount, best, 0.1 * best);
    EXPECT_EQ(tuner.count(), 3);  // the whole count nearest N*
}

TEST(SplitTuner, KeepsTheCountWithinItsBounds) {
    SplitTuner::Estimates e;
    e.prefixCost = 1.0;
    e.tailCost = 1.0;
    e.tailVariance = 1.0;
    e.prefixVariance = 0.0;  // all noise beyond the split (or Va estimated below zero)
    EXPECT_EQ(SplitTuner::bestCount(e), float(SplitTuner::kMaxCount));
    e.prefixVariance = 1.0;
    e.tailVariance = 0.0;  // nothing beyond the split varies
    EXPECT_EQ(SplitTuner::bestCount(e), float(SplitTuner::kMinCount));
    e.tailVariance = 4.0;
    EXPECT_FLOAT_EQ(SplitTuner::bestCount(e), 2.0f);
}

TEST(SplitTuner, StartsAtItsFirstCountUntilItHasSeenEnough) {
    SplitTuner tuner(2, 2);
    for (int pass = 0; pass + 1 < SplitTuner::kWarmupPasses; ++pass) {
        for (int p = 0; p < 4; ++p) tuner.addSample(p, 1.0f + float(p + pass), 100.0f);
        tuner.addTime(1e-6, 1e-6, 4);
        tuner.update();
        EXPECT_EQ(tuner.count(), SplitTuner::kStartCount);
    }
}

}  // namespace
}  // namespace viscache
