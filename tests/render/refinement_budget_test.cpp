#include "viscache/render/refinement_budget.h"

#include <gtest/gtest.h>

namespace viscache {
namespace {

constexpr double kPass = 0.1;    // seconds of every pass
constexpr double kStep = 0.001;  // seconds of every step, estimated and spent alike

/// The steps granted over passes `from`..`to` (1-based, since the view was set), each spent
/// at its estimate.
int stepsOver(RefinementBudget& b, int from, int to) {
    int total = 0;
    for (int k = from; k <= to; ++k) {
        EXPECT_EQ(b.passesSinceView() + 1, k);
        const int steps = b.stepsBeforePass(kPass, kStep);
        b.spend(steps * kStep);
        total += steps;
    }
    return total;
}

TEST(RefinementBudget, FullShareWhileTheCacheAdaptsThenOneOverThePasses) {
    RefinementBudget b;
    // A tenth of 0.1 s is ten steps of a millisecond, for each of the first 16 passes.
    for (int k = 1; k <= RefinementBudget::kSettlePasses; ++k) {
        const int steps = b.stepsBeforePass(kPass, kStep);
        EXPECT_EQ(steps, 10) << "pass " << k;
        b.spend(steps * kStep);
    }
    // Then 0.1 * 16 / k of the pass: what single passes leave over is carried, so the
    // steps of passes 17..N are the sum of their shares to within one step.
    const int n = 4000;
    double harmonic = 0;
    for (int k = RefinementBudget::kSettlePasses + 1; k <= n; ++k) harmonic += 1.0 / k;
    const double expected = 0.1 * 16 * harmonic * kPass / kStep;
    const int granted = stepsOver(b, RefinementBudget::kSettlePasses + 1, n);
    EXPECT_NEAR(granted, expected, 1.0);
    // Far from the view change, a step every few passes: 0.1 * 16 / 4000 of 0.1 s is 0.04
    // ms a pass, so 25 passes earn one step.
    EXPECT_NEAR(stepsOver(b, n + 1, n + 250), 250 * 0.1 * 16 / (n + 125) * kPass / kStep, 1.0);
}

TEST(RefinementBudget, AMovedCameraRestoresTheFullShare) {
    RefinementBudget b;
    stepsOver(b, 1, 1000);
    EXPECT_LT(b.stepsBeforePass(kPass, kStep), 10);
    b.viewChanged();
    EXPECT_EQ(b.passesSinceView(), 0);
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 10);
}

TEST(RefinementBudget, AMovedCameraForgivesWhatTheOldViewOwed) {
    RefinementBudget b;
    ASSERT_EQ(b.stepsBeforePass(kPass, kStep), 10);
    b.spend(1.0);  // a second of steps: a hundred passes' share
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 0);
    b.viewChanged();
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 10);
}

TEST(RefinementBudget, StepsThatTookLongerArePaidBackByLaterPasses) {
    RefinementBudget b;
    ASSERT_EQ(b.stepsBeforePass(kPass, kStep), 10);
    b.spend(0.035);  // the ten steps took 35 ms, not 10: 25 ms over the first pass's share
    // Passes 2 and 3 earn 20 ms, all of it owed; pass 4 earns 10 ms with 5 ms still owed.
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 0);
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 0);
    EXPECT_EQ(b.stepsBeforePass(kPass, kStep), 5);
}

TEST(RefinementBudget, ALongPassBuysAtMostTheMostStepsAndSavesNothingBeyond) {
    RefinementBudget b;
    EXPECT_EQ(b.stepsBeforePass(1000.0, kStep), RefinementBudget::kMaxSteps);
    b.spend(RefinementBudget::kMaxSteps * kStep);
    // Nothing of the long pass's share is left for the next pass.
    EXPECT_EQ(b.stepsBeforePass(0.0, kStep), 0);
    // No estimate of a step yet, or a pass of no time: no steps, and no harm.
    EXPECT_EQ(b.stepsBeforePass(kPass, 0.0), 0);
    EXPECT_EQ(b.stepsBeforePass(-1.0, kStep), 0);
}

}  // namespace
}  // namespace viscache
