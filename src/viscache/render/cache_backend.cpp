#include "viscache/render/cache_backend.h"

#include "viscache/cache/query.h"

namespace viscache {

CacheBackend::CacheBackend(const EmbreeScene& accel, VisibilityCache& cache,
                                   const RecordGrid& grid, const CacheBackendSettings& settings)
    : m_accel(accel), m_cache(cache), m_grid(grid), m_extender(accel, cache, grid), m_exact(accel),
      m_settings(settings), m_farAway(4.0f * length(accel.boundsMax() - accel.boundsMin())) {}

bool CacheBackend::nextVertex(Vec3 p, Vec3 ng, Vec3 dir, int bounce, bool specular, float u,
                                  SurfaceHit* hit) const {
    // The camera ray, the first bounces and specular directions keep the exact geometry.
    if (bounce < m_settings.fromBounce || specular || lengthSquared(ng) == 0.0f)
        return m_exact.nextVertex(p, ng, dir, bounce, specular, u, hit);
    CachedHit c;
    if (!m_extender.extend(p, ng, dir, u, m_settings.lookup, &c)) return false;
    if (c.record != kInvalidId) m_cache.addUtility(c.record, 1.0f / float(bounce));  // SPEC 5
    const Scene& scene = m_accel.scene();
    hit->t = distance(p, c.p);
    hit->p = c.p;
    // The texel stores the shading normal only; it stands in for the geometric one.
    hit->ns = c.ns;
    hit->ng = c.ns;
    hit->uv = c.uv;
    hit->meshId = c.meshId;
    hit->primId = kInvalidId;
    hit->materialId = c.materialId;
    hit->lightId = c.meshId != kInvalidId ? scene.meshes[c.meshId].lightId : kInvalidId;
    return true;
}

float CacheBackend::lightVisibility(Vec3 p, Vec3 ng, int bounce, Vec3 wi,
                                        float distance) const {
    if (!m_settings.shadowRays || bounce < m_settings.fromBounce ||
        m_settings.lookup == LookupMode::kOracle)
        return m_exact.lightVisibility(p, ng, bounce, wi, distance);
    Vec3 target = p + wi * std::min(distance, m_farAway);
    CachedVisibility answer = cachedVisibility(m_cache, p, ng, target, {}, &m_grid);
    if (answer.visibility < 0.0f) return m_exact.lightVisibility(p, ng, bounce, wi, distance);
    return answer.visibility;
}

}  // namespace viscache
