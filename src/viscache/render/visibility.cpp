#include "viscache/render/visibility.h"

#include <algorithm>

namespace viscache {

void VisibilityBackend::nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                                     bool* found) const {
    for (size_t i = 0; i < count; ++i) found[i] = nextVertex(queries[i], &hits[i]);
}

void VisibilityBackend::lightVisibilities(const ShadowQuery* queries, size_t count,
                                          float* visibility) const {
    for (size_t i = 0; i < count; ++i) visibility[i] = lightVisibility(queries[i]);
}

bool ExactVisibility::nextVertex(const ExtensionQuery& q, SurfaceHit* hit) const {
    return m_accel.intersect(Ray{m_accel.offsetOrigin(q.p, q.ng, q.dir), q.dir}, hit);
}

void ExactVisibility::nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                                   bool* found) const {
    // As a stream: EmbreeScene completes the hits of a chunk together (see intersectStream).
    // A chunk of camera rays (a tile's pixels in rows, from one eye) is traced as packets.
    constexpr size_t kChunk = 256;
    Ray rays[kChunk];
    for (size_t begin = 0; begin < count; begin += kChunk) {
        const size_t n = std::min(kChunk, count - begin);
        bool cameraRays = true;
        for (size_t i = 0; i < n; ++i) {
            const ExtensionQuery& q = queries[begin + i];
            rays[i] = Ray{m_accel.offsetOrigin(q.p, q.ng, q.dir), q.dir};
            cameraRays &= q.bounce == 0 && !q.specular;  // not a mirror's reflections
        }
        m_accel.intersectStream(rays, n, hits + begin, found + begin, cameraRays);
    }
}

void ExactVisibility::lightVisibilities(const ShadowQuery* queries, size_t count,
                                        float* visibility) const {
    constexpr size_t kChunk = 256;
    Ray rays[kChunk];
    bool blocked[kChunk];
    for (size_t begin = 0; begin < count; begin += kChunk) {
        const size_t n = std::min(kChunk, count - begin);
        for (size_t i = 0; i < n; ++i) {
            const ShadowQuery& q = queries[begin + i];
            rays[i] = m_accel.shadowRay(q.p, q.ng, q.wi, q.distance);
        }
        m_accel.occludedStream(rays, n, blocked, false);
        for (size_t i = 0; i < n; ++i) visibility[begin + i] = blocked[i] ? 0.0f : 1.0f;
    }
}

float ExactVisibility::lightVisibility(const ShadowQuery& q) const {
    const Ray shadow = m_accel.shadowRay(q.p, q.ng, q.wi, q.distance);
    return m_accel.occluded(shadow) ? 0.0f : 1.0f;
}

}  // namespace viscache
