#include "viscache/cache/correlation.h"

#include <cmath>

#include "viscache/util/rng.h"

namespace viscache {

CorrelationEstimator::CorrelationEstimator(int directions) {
    int side = std::max(1, int(std::sqrt(double(directions))));
    Rng rng(0xc0331a7e);
    m_directions.reserve(size_t(side) * side);
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            // Jittered strata of (cos theta, phi): uniform in solid angle.
            float z = (float(i) + rng.nextFloat()) / float(side);
            float phi = 2.0f * kPi * (float(j) + rng.nextFloat()) / float(side);
            float s = safeSqrt(1.0f - z * z);
            m_directions.emplace_back(s * std::cos(phi), s * std::sin(phi), z);
        }
}

float CorrelationEstimator::agreement(const VisibilityCache& cache, uint32_t a, uint32_t b) const {
    const Record& ra = cache.record(a);
    const Record& rb = cache.record(b);
    // "Fixed per record": the shared strata are rotated about the normal by an angle
    // derived from the record, so neighbouring records do not probe identical directions.
    float angle = float(hashSeed(ra.serial) >> 40) * (2.0f * kPi / float(1 << 24));
    float c = std::cos(angle), s = std::sin(angle);
    const float footprint = 4.0f / float(cache.layout().resolution());
    int agree = 0;
    for (const Vec3& local : m_directions) {
        Vec3 d = ra.frame.toWorld(Vec3(c * local.x - s * local.y, s * local.x + c * local.y, local.z));
        float t = cache.distanceAlong(a, d);
        if (t < 0.0f) continue;
        if (std::isinf(t)) {
            // x is at infinity along d: b agrees if it also sees nothing that way.
            agree += std::isinf(cache.distanceAlong(b, d));
            continue;
        }
        Vec3 x = ra.p + d * t;
        Vec3 toX = x - rb.p;
        float lenB = length(toX);
        if (!(lenB > 0.0f)) continue;
        Vec3 dB = toX / lenB;
        float tB = cache.distanceAlong(b, dB);
        if (tB < 0.0f || std::isinf(tB)) continue;  // not captured, or b sees past x
        Vec3 xB = rb.p + dB * tB;
        // At least two texel footprints of b's map at that distance, so grazing surfaces
        // and quantisation do not read as disagreement.
        float tau = std::max(kCorrelationTolerance * t, 2.0f * footprint * lenB);
        agree += lengthSquared(x - xB) < tau * tau;
    }
    return float(agree) / float(m_directions.size());
}

float CorrelationEstimator::correlation(const VisibilityCache& cache, uint32_t slot) const {
    const Record& r = cache.record(slot);
    float sum = 0.0f;
    int count = 0;
    for (uint32_t n : r.neighbours) {
        if (n == kInvalidId || !cache.alive(n)) continue;
        sum += agreement(cache, slot, n);
        ++count;
    }
    return count ? sum / float(count) : 0.0f;
}

}  // namespace viscache
