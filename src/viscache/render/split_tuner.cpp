#include "viscache/render/split_tuner.h"

#include <algorithm>
#include <cmath>

namespace viscache {

SplitTuner::SplitTuner(int width, int height)
    : m_pixels(size_t(std::max(0, width)) * size_t(std::max(0, height))) {}

void SplitTuner::addSample(int pixel, float x, float tailVariance) {
    if (pixel < 0 || size_t(pixel) >= m_pixels.size() || !std::isfinite(x)) return;
    PixelMoments& p = m_pixels[size_t(pixel)];
    p.n += 1.0f;
    p.sum += x;
    p.sumSq += x * x;
    if (m_count >= 2) {
        p.measured += 1.0f;
        p.tailVariance += tailVariance;
    }
    p.inverseCount += 1.0f / float(m_count);
}

void SplitTuner::addTime(double prefixSeconds, double tailSeconds, size_t samples) {
    m_prefixNs.fetch_add(int64_t(prefixSeconds * 1e9), std::memory_order_relaxed);
    m_tailNs.fetch_add(int64_t(tailSeconds * 1e9), std::memory_order_relaxed);
    m_samples.fetch_add(int64_t(samples), std::memory_order_relaxed);
}

float SplitTuner::bestCount(const Estimates& e) {
    if (!(e.tailVariance > 0.0) || !(e.tailCost > 0.0)) return float(kMinCount);
    if (!(e.prefixVariance > 0.0) || !(e.prefixCost > 0.0)) return float(kMaxCount);
    const double n = std::sqrt(e.tailVariance * e.prefixCost / (e.prefixVariance * e.tailCost));
    return float(std::clamp(n, double(kMinCount), double(kMaxCount)));
}

void SplitTuner::update() {
    const int64_t samples = m_samples.load();
    m_continuations += double(samples - m_samplesAtUpdate) * double(m_count);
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
    e.bestCount = bestCount(e);
    m_estimates = e;
    m_count = int(std::lround(e.bestCount));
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
