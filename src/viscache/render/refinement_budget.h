#pragma once
// How much of a progressive render `cache-path` spends refining its cache when the user
// leaves that to the renderer (paper 4.2: refinement steps between passes).

namespace viscache {

/// Refinement steps before each pass, as a share of the render time that is full while the
/// cache adapts to a new view and falls as the view stays: kShare for the first
/// kSettlePasses passes after the view was set, then kShare * kSettlePasses / k at the k-th.
/// A static view of N passes so spends about kShare * (kSettlePasses / N) *
/// (1 + ln(N / kSettlePasses)) of its time refining, and a view change starts over. The
/// budget is kept in seconds and charged with what the steps took, so a step that costs
/// more than its estimate is paid back by later passes, and a share smaller than one step
/// per pass runs a step every few passes.
class RefinementBudget {
public:
    /// Share of the render time while the cache adapts to the view.
    static constexpr double kShare = 0.1;
    /// Passes after a view change at the full share.
    static constexpr int kSettlePasses = 16;
    /// Most steps before one pass (a long pass does not buy a pause of seconds).
    static constexpr int kMaxSteps = 256;

    /// The share of the k-th pass after the view was set (k >= 1).
    static double share(int passesSinceView);

    /// Steps to run before the next pass, from the last pass's seconds and the estimated
    /// seconds of one step; counts the pass towards the view's passes.
    int stepsBeforePass(double lastPassSeconds, double stepSeconds);
    /// Charges the budget with the seconds that steps (and what came with them) took.
    void spend(double seconds) { m_seconds -= seconds; }
    /// The camera moved: the cache adapts at the full share again, whatever the old view
    /// still owed.
    void viewChanged() {
        m_passes = 0;
        m_seconds = m_seconds > 0.0 ? m_seconds : 0.0;
    }

    /// Passes counted since the view was set.
    int passesSinceView() const { return m_passes; }

private:
    int m_passes = 0;
    double m_seconds = 0.0;  // refinement time earned and not yet spent (negative: overspent)
};

}  // namespace viscache
