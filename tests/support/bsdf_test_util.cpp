#include "support/bsdf_test_util.h"

#include <cmath>

#include "support/chi_square.h"
#include "viscache/util/rng.h"

namespace viscache::test {

Vec3 direction(float cosTheta, float phi) {
    float s = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
    return {s * std::cos(phi), s * std::sin(phi), cosTheta};
}

Estimate integrateSphere(const std::function<double(Vec3)>& g, int nz, int nphi, int repeats,
                         uint64_t seed) {
    std::vector<double> results;
    for (int r = 0; r < repeats; ++r) {
        Rng rng(hashSeed(seed, r));
        double sum = 0;
        for (int i = 0; i < nz; ++i)
            for (int j = 0; j < nphi; ++j) {
                float z = -1 + 2 * (i + rng.nextFloat()) / nz;
                float phi = 2 * kPi * (j + rng.nextFloat()) / nphi;
                sum += g(direction(z, phi));
            }
        results.push_back(sum * 4 * kPi / (double(nz) * nphi));
    }
    Estimate e;
    for (double v : results) e.mean += v / repeats;
    double var = 0;
    for (double v : results) var += (v - e.mean) * (v - e.mean) / (repeats - 1);
    e.stderror = std::sqrt(var / repeats);
    return e;
}

SampleStats sampleStats(const Material& m, Vec2 uv, Vec3 wo, int n, uint64_t seed) {
    SampleStats st;
    Rng rng(seed);
    double s1 = 0, s2 = 0, t1 = 0, t2 = 0;
    for (int k = 0; k < n; ++k) {
        float uc = rng.nextFloat();
        Vec2 u = rng.next2D();
        auto s = m.sample(uv, wo, uc, u);
        if (!s) continue;
        double w = s->f.average() * std::abs(s->wi.z) / s->pdf;
        if (!std::isfinite(w) || !isFinite(s->wi) || !(s->pdf > 0)) {
            ++st.nonFinite;
            continue;
        }
        t1 += w;
        t2 += w * w;
        if (!s->specular) {
            s1 += w;
            s2 += w * w;
            Color f = m.eval(uv, wo, s->wi);
            float p = m.pdf(uv, wo, s->wi);
            // sample() must return exactly eval() and pdf() (LobeMix recomputes them).
            if (std::abs(f.average() - s->f.average()) > 1e-5f * std::max(1.0f, f.average()) ||
                std::abs(p - s->pdf) > 1e-5f * std::max(1.0f, p))
                ++st.failures;
        }
    }
    auto finish = [n](double a, double b) {
        Estimate e;
        e.mean = a / n;
        e.stderror = std::sqrt(std::max(0.0, b / n - e.mean * e.mean) / n);
        return e;
    };
    st.smoothAlbedo = finish(s1, s2);
    st.totalAlbedo = finish(t1, t2);
    return st;
}

double chiSquarePValue(const Material& m, Vec2 uv, Vec3 wo, int nz, int nphi, int samples,
                       uint64_t seed) {
    std::vector<double> observed(size_t(nz) * nphi, 0), expected(size_t(nz) * nphi, 0);
    auto bin = [&](Vec3 w) {
        int i = std::min(nz - 1, int((w.z + 1) / 2 * nz));
        float phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += 2 * kPi;
        int j = std::min(nphi - 1, int(phi / (2 * kPi) * nphi));
        return size_t(std::max(0, i)) * nphi + j;
    };
    Rng rng(seed);
    for (int k = 0; k < samples; ++k) {
        float uc = rng.nextFloat();
        Vec2 u = rng.next2D();
        auto s = m.sample(uv, wo, uc, u);
        if (s && !s->specular) observed[bin(s->wi)] += 1;
    }
    // Expected counts: the pdf integrated over each bin with a 12 x 12 midpoint rule.
    const int sub = 12;
    for (int i = 0; i < nz; ++i)
        for (int j = 0; j < nphi; ++j) {
            double sum = 0;
            for (int a = 0; a < sub; ++a)
                for (int b = 0; b < sub; ++b) {
                    float z = -1 + 2 * (i + (a + 0.5f) / sub) / nz;
                    float phi = 2 * kPi * (j + (b + 0.5f) / sub) / nphi;
                    sum += m.pdf(uv, wo, direction(z, phi));
                }
            double area = 4 * kPi / (double(nz) * nphi);
            expected[size_t(i) * nphi + j] = sum / (sub * sub) * area * samples;
        }
    ChiSquareResult r = chiSquare(observed, expected);
    // The midpoint rule can miss a sliver of the pdf's support, so a few samples in bins it
    // calls impossible are tolerated; many mean the sampler leaves the pdf's support.
    if (r.impossible > 20) return 0;
    return r.pValue;
}

}  // namespace viscache::test
