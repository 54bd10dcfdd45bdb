#include "viscache/analysis/cache_view.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "viscache/cache/paraboloid.h"
#include "viscache/cache/texel.h"

namespace viscache {

namespace {

uint8_t toByte(float v) { return uint8_t(clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

void put(std::vector<uint8_t>& rgba, size_t pixel, Vec3 c, float alpha) {
    rgba[4 * pixel + 0] = toByte(c.x);
    rgba[4 * pixel + 1] = toByte(c.y);
    rgba[4 * pixel + 2] = toByte(c.z);
    rgba[4 * pixel + 3] = toByte(alpha);
}

/// Each live record's overlay value in [0, 1], by slot.
std::vector<float> recordValues(const VisibilityCache& cache, RecordValue value) {
    std::vector<float> v(cache.capacity(), 0.0f);
    const std::vector<uint32_t> slots = cache.liveSlots();
    if (slots.empty()) return v;
    if (value == RecordValue::kImportance) {
        // By rank: gamma crowds near its lowest values, and the cells should tell apart.
        std::vector<uint32_t> order = slots;
        std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            return cache.record(a).gamma < cache.record(b).gamma;
        });
        for (size_t i = 0; i < order.size(); ++i)
            v[order[i]] = order.size() > 1 ? float(i) / float(order.size() - 1) : 0.5f;
        return v;
    }
    float hi = 0.0f;
    for (uint32_t s : slots) hi = std::max(hi, cache.utility(s));
    for (uint32_t s : slots)
        v[s] = hi > 0.0f ? std::sqrt(std::max(cache.utility(s), 0.0f) / hi) : 0.0f;
    return v;
}

}  // namespace

PrimaryHits tracePrimaryHits(const EmbreeScene& accel, const PerspectiveCamera& camera) {
    PrimaryHits hits;
    hits.width = camera.width();
    hits.height = camera.height();
    const size_t n = size_t(hits.width) * size_t(hits.height);
    hits.points.assign(n, Vec3());
    hits.distances.assign(n, kInfinity);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, hits.height), [&](const tbb::blocked_range<int>& r) {
            for (int y = r.begin(); y < r.end(); ++y)
                for (int x = 0; x < hits.width; ++x) {
                    const Ray ray = camera.generateRay(float(x) + 0.5f, float(y) + 0.5f);
                    SurfaceHit hit;
                    if (!accel.intersect(ray, &hit)) continue;
                    const size_t i = size_t(y) * hits.width + x;
                    hits.points[i] = hit.p;
                    hits.distances[i] = length(hit.p - ray.origin);
                }
        });
    return hits;
}

std::vector<uint8_t> recordOverlay(const VisibilityCache& cache, const PrimaryHits& hits,
                                   const PerspectiveCamera& camera, RecordValue value) {
    const size_t n = size_t(hits.width) * size_t(hits.height);
    std::vector<uint8_t> rgba(4 * n, 0);
    if (cache.size() == 0) return rgba;
    const std::vector<float> values = recordValues(cache, value);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i < r.end(); ++i) {
            if (hits.distances[i] == kInfinity) continue;
            uint32_t slot;
            if (cache.nearest(hits.points[i], 1, &slot) == 0) continue;
            put(rgba, i, colourRamp(values[slot]), 1.0f);
        }
    });
    // Records in view (not behind what the pixel sees) as white dots of 3 x 3 pixels.
    const Vec3 eye = camera.position();
    for (uint32_t s : cache.liveSlots()) {
        float px, py;
        const Vec3 p = cache.record(s).p;
        if (!camera.project(p, &px, &py)) continue;
        const int cx = int(px), cy = int(py);
        if (cx < 0 || cy < 0 || cx >= hits.width || cy >= hits.height) continue;
        if (length(p - eye) > hits.distances[size_t(cy) * hits.width + cx] * 1.02f) continue;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int x = cx + dx, y = cy + dy;
                if (x < 0 || y < 0 || x >= hits.width || y >= hits.height) continue;
                put(rgba, size_t(y) * hits.width + x, Vec3(1, 1, 1), 1.0f);
            }
    }
    return rgba;
}

std::vector<uint8_t> distanceMapImage(const VisibilityCache& cache, uint32_t slot) {
    const int R = cache.layout().resolution();
    std::vector<uint8_t> rgba(size_t(4) * R * R, 0);
    const DistanceMap map = cache.distanceMap(slot);
    float lo = kInfinity, hi = 0.0f;
    for (int iy = 0; iy < R; ++iy)
        for (int ix = 0; ix < R; ++ix) {
            if (cache.layout().index(ix, iy) < 0) continue;
            const float d = distanceValue(map.at(ix, iy));
            if (d == kInfinity || !(d > 0.0f)) continue;
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    const float span = hi > lo ? std::log(hi / lo) : 1.0f;
    for (int iy = 0; iy < R; ++iy)
        for (int ix = 0; ix < R; ++ix) {
            if (cache.layout().index(ix, iy) < 0) continue;
            const float d = distanceValue(map.at(ix, iy));
            const size_t i = size_t(iy) * R + ix;
            if (d == kInfinity || !(d > 0.0f)) {
                put(rgba, i, Vec3(0.15f, 0.25f, 0.6f), 1.0f);
                continue;
            }
            const float t = 1.0f - std::log(d / lo) / span;
            put(rgba, i, Vec3(t, t, t) * 0.9f + Vec3(0.05f, 0.05f, 0.05f), 1.0f);
        }
    return rgba;
}

Vec3 colourRamp(float t) {
    // Viridis at nine stops, linearly interpolated (sRGB values, as displayed).
    static const Vec3 stops[9] = {
        {0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
        {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
        {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};
    const float x = clamp(t, 0.0f, 1.0f) * 8.0f;
    const int i = std::min(int(x), 7);
    const float f = x - float(i);
    return stops[i] * (1.0f - f) + stops[i + 1] * f;
}

}  // namespace viscache
