#include "viscache/render/split_tuner.h"

#include <algorithm>
#include <cmath>

namespace viscache {

SplitTuner::SplitTuner(int width, int height)
    : m_pixels(size_t(std::max(0, width)) * size_t(std::max(0, height))) {}

int SplitTuner::countFor(float u) const {
    const int whole = int(m_mean);
    return whole + (u < m_mean - float(whole) ? 1 : 0);
}

float SplitTuner::measuredShare() const {
    if (m_mean >= 2.0f) return 1.0f;
    return m_mean - 1.0f;  // between 1 and 2: the share that takes 2
}

void SplitTuner::addSample(int pixel, float x, float measuredWeight, float tailVariance) {
    if (pixel < 0 || size_t(pixel) >= m_pixels.size() || !std::isfinite(x)) return;
    const int whole = int(m_mean);
    const float f = m_mean - float(whole);
    PixelMoments& p = m_pixels[size_t(pixel)];
    p.n += 1.0f;
    p.sum += x;
    p.sumSq += x * x;
    p.measured += measuredWeight;
    p.tailVariance += measuredWeight > 0.0f ? tailVariance : 0.0f;
    p.inverseCount += (1.0f - f) / float(whole) + f / float(whole + 1);
}

void SplitTuner::addTime(double prefixSeconds, double tailSeconds, size_t samples) {
    m_prefixNs.fetch_add(int64_t(prefixSeconds * 1e9), std::memory_order_relaxed);
    m_tailNs.fetch_add(int64_t(tailSeconds * 1e9), std::memory_order_relaxed);
    m_samples.fetch_add(int64_t(samples), std::memory_order_relaxed);
}

float SplitTuner::bestCount(const Estimates& e) {
    if (!(e.tailVariance > 0.0) || !(e.tailCost > 0.0)) return kMinCount;
    if (!(e.prefixVariance > 0.0) || !(e.prefixCost > 0.0)) return kMaxCount;
    const double n = std::sqrt(e.tailVariance * e.prefixCost / (e.prefixVariance * e.tailCost));
    return float(std::clamp(n, double(kMinCount), double(kMaxCount)));
}

void SplitTuner::update() {
    const int64_t samples = m_samples.load();
    m_continuations += double(samples - m_samplesAtUpdate) * m_mean;
    m_samplesAtUpdate = samples;
    if (++m_passes < kWarmupPasses || samples == 0 || m_continuations <= 0.0) return;

    Estimates e;
    for (const PixelMoments& p : m_pixels) {
        if (p.n < 2.0f || !(p.measured > 0.0f)) continue;
        const double mean = double(p.sum) / p.n;
        const double variance =
            std::max(0.0, (double(p.sumSq) - double(p.sum) * mean) / (double(p.n) - 1.0));
        const double tail = double(p.tailVariance) / p.measured;
        const double weight = 1.0 / (mean * mean + 0.01);  // relMSE's (image_metrics)
        e.tailVariance += weight * tail;
        e.prefixVariance += weight * (variance - tail * double(p.inverseCount) / p.n);
    }
    e.prefixCost = double(m_prefixNs.load()) * 1e-9 / double(samples);
    e.tailCost = double(m_tailNs.load()) * 1e-9 / m_continuations;
    m_estimates = e;
    m_mean = bestCount(e);
}

void SplitTuner::reset() {
    std::fill(m_pixels.begin(), m_pixels.end(), PixelMoments{});
    m_passes = 0;
    m_prefixNs = 0;
    m_tailNs = 0;
    m_samples = 0;
    m_samplesAtUpdate = 0;
    m_continuations = 0.0;
}

}  // namespace viscache
