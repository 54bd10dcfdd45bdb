#include "viscache/cache/correlation.h"

#include <cmath>

#include "viscache/util/error.h"
#include "viscache/util/rng.h"

namespace viscache {

CorrelationEstimator::CorrelationEstimator(const MapLayout& layout, int directions)
    : m_resolution(layout.resolution()) {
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
            m_texels.push_back(uint32_t(layout.indexOf(m_directions.back())));
        }
}

float CorrelationEstimator::agreement(const VisibilityCache& cache, uint32_t a, uint32_t b) const {
    const Record& ra = cache.record(a);
    const Record& rb = cache.record(b);
    const MapLayout& layout = cache.layout();
    if (m_texels.size() != m_directions.size() || m_resolution != layout.resolution())
        throw Error("CorrelationEstimator used with a cache of another map resolution");
    const Texel* mapA = cache.texels(a);
    const float footprint = 4.0f / float(layout.resolution());
    int agree = 0;
    for (size_t k = 0; k < m_directions.size(); ++k) {
        float t = float(mapA[m_texels[k]].distance);
        Vec3 d = ra.frame.toWorld(m_directions[k]);
        if (std::isinf(t)) {
            // x is at infinity along d: b agrees if it also sees nothing that way.
            agree += std::isinf(cache.distanceAlong(b, d));
            continue;
        }
        Vec3 x = ra.p + d * t;
        Vec3 toX = x - rb.p;
        float lenB = length(toX);
        if (!(lenB > 0.0f)) continue;
        // b must be in front of the face a sees at x: the two faces of a wall thinner than
        // tau are different surfaces, though their points lie within tau of each other.
        Vec3 nx = faceForward(decodeOctahedralDirection(mapA[m_texels[k]].normal), -d);
        if (dot(nx, toX) >= 0.0f) continue;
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

void CorrelationEstimator::see(const VisibilityCache& cache, uint32_t slot, SeenPoints* out) const {
    const Record& r = cache.record(slot);
    if (m_texels.size() != m_directions.size() || m_resolution != cache.layout().resolution())
        throw Error("CorrelationEstimator used with a cache of another map resolution");
    const Texel* map = cache.texels(slot);
    // Whole vectors of the widest lanes a target may have (AVX-512: 16 floats), and more.
    constexpr size_t kPad = 64;
    const size_t n = m_directions.size(), padded = (n + kPad - 1) / kPad * kPad;
    for (std::vector<float>* v : {&out->x, &out->y, &out->z, &out->nx, &out->ny, &out->nz, &out->dx,
                                  &out->dy, &out->dz, &out->t})
        v->assign(padded, 0.0f);
    out->count = n;
    for (size_t k = 0; k < n; ++k) {
        // As agreement() computes them, operation for operation.
        const float t = float(map[m_texels[k]].distance);
        const Vec3 d = r.frame.toWorld(m_directions[k]);
        out->dx[k] = d.x;
        out->dy[k] = d.y;
        out->dz[k] = d.z;
        out->t[k] = t;
        if (std::isinf(t)) continue;
        const Vec3 x = r.p + d * t;
        const Vec3 nx = faceForward(decodeOctahedralDirection(map[m_texels[k]].normal), -d);
        out->x[k] = x.x;
        out->y[k] = x.y;
        out->z[k] = x.z;
        out->nx[k] = nx.x;
        out->ny[k] = nx.y;
        out->nz[k] = nx.z;
    }
}

float CorrelationEstimator::correlation(const VisibilityCache& cache, uint32_t slot) const {
    const Record& r = cache.record(slot);
    static thread_local SeenPoints seen;
    bool seenReady = false;
    float sum = 0.0f;
    int count = 0;
    for (uint32_t n : r.neighbours) {
        if (n == kInvalidId || !cache.alive(n)) continue;
        if (!seenReady) {
            see(cache, slot, &seen);
            seenReady = true;
        }
        sum += float(detail::agreeingDirections(cache, n, seen)) / float(m_directions.size());
        ++count;
    }
    return count ? sum / float(count) : 0.0f;
}

}  // namespace viscache
