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
// the split. N* need not be whole: a path splits into floor(N*) or floor(N*) + 1 at random,
// so that on average it takes N* continuations. Any count leaves the image's expectation
// unchanged, so choosing it from earlier passes adds no bias. The times make the choice
// depend on the machine: a render with `--split auto` is not repeated bit for bit by the
// same seed, as cache-path's automatic refinement is not.

#include <atomic>
#include <cstdint>
#include <vector>

namespace viscache {

/// The split count's distribution for a pass, and the statistics that choose the next one.
class SplitTuner {
public:
    /// Counts are kept within [kMinCount, kMaxCount].
    static constexpr float kMinCount = 1.0f;
    static constexpr float kMaxCount = 8.0f;
    /// The count of the first passes, before the statistics say more.
    static constexpr float kStartCount = 2.0f;
    /// Passes of statistics before the first choice.
    static constexpr int kWarmupPasses = 4;

    /// Statistics for an image of width x height pixels.
    SplitTuner(int width, int height);

    /// Mean continuations per split in this pass.
    float mean() const { return m_mean; }
    /// The continuations of one path, for `u` uniform in [0, 1): floor(mean) or one more.
    int countFor(float u) const;
    /// Whether countFor depends on u (the mean is not whole): a path then draws u.
    bool drawsCount() const { return m_mean != float(int(m_mean)); }
    /// P(count >= 2): the share of paths whose continuations measure Vb.
    float measuredShare() const;

    /// One camera sample of pixel `pixel`: its estimate x (channel mean), and whether its
    /// continuations measured the tail variance (count >= 2, or the path ended before the
    /// split: then with weight measuredShare()) with tailVariance the unbiased variance of
    /// its continuations' full-weight estimates N * T_c (0 where it did not split).
    /// Thread-safe for samples of different pixels (a pass's tiles are disjoint).
    void addSample(int pixel, float x, float measuredWeight, float tailVariance);
    /// Seconds a batch spent before and after its paths split, and its camera samples.
    /// Thread-safe.
    void addTime(double prefixSeconds, double tailSeconds, size_t samples);

    /// Chooses the next pass's mean from everything so far (between passes, one thread).
    void update();
    /// The camera moved: the statistics start over (the mean stays as it was).
    void reset();

    /// The estimates behind the last choice, for reports and tests: Va, Vb (relMSE-weighted
    /// sums over pixels), c0 and c1 (seconds per camera sample, per continuation).
    struct Estimates {
        double prefixVariance = 0, tailVariance = 0, prefixCost = 0, tailCost = 0;
    };
    Estimates estimates() const { return m_estimates; }

    /// N* for these estimates, kept within the bounds (kMaxCount where Va <= 0).
    static float bestCount(const Estimates& e);

private:
    struct PixelMoments {
        float n = 0, sum = 0, sumSq = 0;
        float measured = 0, tailVariance = 0;  // weight of the samples that measured Vb, their sum
        float inverseCount = 0;                // sum of E[1/N] over the samples
    };
    std::vector<PixelMoments> m_pixels;
    float m_mean = kStartCount;
    int m_passes = 0;
    // Nanoseconds and samples of batches since reset (atomics: tiles end concurrently), and the
    // sum over them of their pass's mean count (continuations per camera sample).
    std::atomic<int64_t> m_prefixNs{0}, m_tailNs{0};
    std::atomic<int64_t> m_samples{0};
    int64_t m_samplesAtUpdate = 0;
    double m_continuations = 0;
    Estimates m_estimates;
};

}  // namespace viscache
