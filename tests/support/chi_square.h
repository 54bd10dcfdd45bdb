#pragma once
// Pearson's chi-square goodness-of-fit test for sampler tests (as Nori and Mitsuba test their
// warps): observed histogram against expected counts from the claimed density.

#include <cmath>
#include <cstddef>
#include <vector>

namespace viscache::test {

/// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes: series below a + 1,
/// continued fraction above).
inline double gammaQ(double a, double x) {
    if (x <= 0) return 1.0;
    double gln = std::lgamma(a);
    if (x < a + 1) {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int n = 0; n < 10000; ++n) {
            ap += 1;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::abs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (std::abs(del - 1) < 1e-15) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

/// Result of chiSquare(): the statistic, degrees of freedom and p-value.
struct ChiSquareResult {
    double statistic = 0;
    int dof = 0;
    double pValue = 1;
    /// Observed counts where the expected count is 0 (a sampler that hits impossible bins).
    double impossible = 0;
};

/// Compares `observed` with `expected` counts (same total). Bins expected below `minExpected`
/// are pooled (the chi-square approximation needs about 5 per bin).
inline ChiSquareResult chiSquare(const std::vector<double>& observed,
                                 const std::vector<double>& expected, double minExpected = 5) {
    ChiSquareResult r;
    double pooledObs = 0, pooledExp = 0;
    int bins = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] <= 0) {
            r.impossible += observed[i];
            continue;
        }
        if (expected[i] < minExpected) {
            pooledObs += observed[i];
            pooledExp += expected[i];
            continue;
        }
        r.statistic += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
        ++bins;
    }
    if (pooledExp > 0) {
        r.statistic += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
        ++bins;
    }
    r.dof = bins - 1;
    r.pValue = r.dof > 0 ? gammaQ(0.5 * r.dof, 0.5 * r.statistic) : 1.0;
    return r;
}

}  // namespace viscache::test
