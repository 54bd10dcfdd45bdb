#pragma once
// How many continuations a splitting path tracer gives each path (`--split auto`), chosen
// between passes from the render's own samples and times.
//
// A camera sample's estimate is X = P + (1/N) sum_c T_c: what the path gathers before the
// split and the mean of N continuations beyond it. Its variance is Va + Vb / N, where Vb is
// the variance of one continuation given the prefix and Va the rest; its cost c0 + N c1.
// Their product (which an equal-time error follows) is least at N* = sqrt(Vb c0 / (Va c1)).
// This is the global form of efficiency-aware splitting (ADRRS, Vorba and Krivanek 2016;
// EARS, Rath et al. 2022): one count for the image, where they learn one per region.
//
// Vb comes from the spread of a sample's own continuations; Va from the spread of a pixel's
// samples, less the part that Vb / N explains. Both are weighted as relMSE weighs a pixel
// (1 / (mean^2 + 0.01)). c0 and c1 are the measured seconds of the rounds before and after
// the split. The count is N* rounded to a whole number: a continuation that only some paths
// or passes drew would take a thinned subset of its scrambled sequence, and in one process
// at equal time counts drawn between floor(N*) and floor(N*) + 1 per path lost 2-8% against
// the same mean as a whole count (docs/design.md). Any count leaves the image's expectation
// unchanged, so choosing it from earlier passes adds no bias. The times make the choice
// depend on the machine: a render with `--split auto` is not repeated bit for bit by the
// same seed, as cache-path's automatic refinement is not.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace viscache {

/// The split count of a pass, and the statistics that choose the next one.
class SplitTuner {
public:
    /// Counts are kept within [kMinCount, kMaxCount].
    static constexpr int kMinCount = 1;
    static constexpr int kMaxCount = 8;
    /// The count of the first passes, before the statistics say more.
    static constexpr int kStartCount = 2;
    /// Passes of statistics before the first choice.
    static constexpr int kWarmupPasses = 4;

    /// Statistics for an image of width x height pixels.
    SplitTuner(int width, int height);

    /// Continuations per split path in this pass.
    int count() const { return m_count; }

    /// One camera sample of pixel `pixel`: its estimate x (channel mean) and the unbiased
    /// variance of its continuations' full-weight estimates N * T_c (0 where it ended before
    /// the split, which says that much of Vb). A pass of one continuation measures no Vb.
    /// Thread-safe for samples of different pixels (a pass's tiles are disjoint).
    void addSample(int pixel, float x, float tailVariance);
    /// Seconds a batch spent before and after its paths split, and its camera samples.
    /// Thread-safe.
    void addTime(double prefixSeconds, double tailSeconds, size_t samples);

    /// Chooses the next pass's count from everything so far (between passes, one thread).
    void update();
    /// The camera moved: the statistics start over (the count stays as it was).
    void reset();

    /// The estimates behind the last choice, for reports and tests: Va, Vb (relMSE-weighted
    /// sums over pixels), c0 and c1 (seconds per camera sample, per continuation), and the
    /// unrounded N* they give.
    struct Estimates {
        double prefixVariance = 0, tailVariance = 0, prefixCost = 0, tailCost = 0;
        float bestCount = kStartCount;
    };
    Estimates estimates() const { return m_estimates; }

    /// N* for these estimates (not rounded), kept within the bounds (kMaxCount where
    /// Va <= 0).
    static float bestCount(const Estimates& e);

private:
    struct PixelMoments {
        float n = 0, sum = 0, sumSq = 0;
        float measured = 0, tailVariance = 0;  // samples that measured Vb, their sum
        float inverseCount = 0;                // sum of 1/N over the samples
    };
    std::vector<PixelMoments> m_pixels;
    int m_count = kStartCount;
    int m_passes = 0;
    // Nanoseconds and samples of batches since reset (atomics: tiles end concurrently), and the
    // sum over them of their pass's count (continuations per camera sample).
    std::atomic<int64_t> m_prefixNs{0}, m_tailNs{0};
    std::atomic<int64_t> m_samples{0};
    int64_t m_samplesAtUpdate = 0;
    double m_continuations = 0;
    Estimates m_estimates;
};

}  // namespace viscache
