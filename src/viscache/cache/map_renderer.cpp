#include "viscache/cache/map_renderer.h"

#include <tbb/parallel_for.h>

#include "viscache/util/error.h"

namespace viscache {

namespace {
constexpr size_t kRayChunk = 256;
}

MapRenderer::MapRenderer(const EmbreeScene& accel, VisibilityCache& cache)
    : MapRenderer(accel, cache.layout()) {
    m_cache = &cache;
}

MapRenderer::MapRenderer(const EmbreeScene& accel, const MapLayout& layout)
    : m_accel(accel), m_cache(nullptr), m_order(layout.renderOrder()),
      m_offset(originOffsetFor(accel)) {
    const Scene& scene = accel.scene();
    if (scene.meshes.size() >= kNoTexelId)
        throw Error("the visibility cache supports scenes of up to 65534 meshes; this one has " +
                    std::to_string(scene.meshes.size()));
    const int R = layout.resolution();
    m_localDirections.reserve(m_order.size());
    for (uint32_t i : m_order) {
        int ix, iy;
        layout.texel(i, &ix, &iy);
        m_paddedOrder.push_back(layout.paddedIndex(ix, iy));
        m_localDirections.push_back(paraboloid::toDirection(paraboloid::texelCentre(ix, iy, R)));
    }
}

void MapRenderer::renderRange(uint32_t slot, size_t begin, size_t end) const {
    const Record& r = m_cache->record(slot);
    renderRange(r.p, r.frame, m_cache->texels(slot), m_cache->distances(slot), begin, end);
}

void MapRenderer::renderDistances(Vec3 p, const Frame& frame, TexelDistance* out) const {
    renderRange(p, frame, nullptr, out, 0, m_order.size());
}

void MapRenderer::renderRange(Vec3 p, const Frame& frame, Texel* texels,
                              TexelDistance* distances, size_t begin, size_t end) const {
    const Vec3 origin = p + frame.n * m_offset;
    Ray rays[kRayChunk];
    float t[kRayChunk];
    uint32_t mesh[kRayChunk], prim[kRayChunk];
    Vec2 bary[kRayChunk], uv[kRayChunk];
    float distance[kRayChunk], nx[kRayChunk], ny[kRayChunk], nz[kRayChunk];
    uint16_t halfBits[kRayChunk], normal0[kRayChunk], normal1[kRayChunk];
    for (size_t b = begin; b < end; b += kRayChunk) {
        const size_t n = std::min(kRayChunk, end - b);
        for (size_t i = 0; i < n; ++i) rays[i] = Ray{origin, frame.toWorld(m_localDirections[b + i])};
        m_accel.intersectDistances(rays, n, t, mesh, prim, bary, /*coherent=*/true);
        // Distances are measured from the record's point, not the offset origin.
        for (size_t i = 0; i < n; ++i)
            distance[i] =
                mesh[i] == kInvalidId ? kInfinity : t[i] + m_offset * m_localDirections[b + i].z;
        if (!texels) {
            encodeTexels(distance, nullptr, nullptr, nullptr, n, halfBits, nullptr, nullptr);
            for (size_t i = 0; i < n; ++i)
                distances[m_paddedOrder[b + i]].setBits(halfBits[i]);
            continue;
        }
        for (size_t i = 0; i < n; ++i) {
            Vec3 ns(0.0f, 0.0f, 1.0f);  // escaped rays: a unit vector, not stored
            uv[i] = Vec2(0.0f, 0.0f);
            if (mesh[i] != kInvalidId) m_accel.shadingAt(mesh[i], prim[i], bary[i], &ns, &uv[i]);
            nx[i] = ns.x;
            ny[i] = ns.y;
            nz[i] = ns.z;
        }
        encodeTexels(distance, nx, ny, nz, n, halfBits, normal0, normal1);
        for (size_t i = 0; i < n; ++i) {
            Texel& out = texels[m_order[b + i]];
            out.distance.setBits(halfBits[i]);
            distances[m_paddedOrder[b + i]] = out.distance;
            const bool escaped = mesh[i] == kInvalidId;
            out.mesh = escaped ? kNoTexelId : uint16_t(mesh[i]);
            out.normal[0] = escaped ? 0 : normal0[i];
            out.normal[1] = escaped ? 0 : normal1[i];
            out.u = uv[i].x;
            out.v = uv[i].y;
        }
    }
}

void MapRenderer::render(uint32_t slot) const {
    const size_t count = m_order.size();
    const size_t grain = 1024;
    tbb::parallel_for(size_t(0), (count + grain - 1) / grain, [&](size_t c) {
        renderRange(slot, c * grain, std::min(count, (c + 1) * grain));
    });
}

void MapRenderer::renderAll(const std::vector<uint32_t>& slots) const {
    tbb::parallel_for(size_t(0), slots.size(),
                      [&](size_t i) { renderRange(slots[i], 0, m_order.size()); });
}

}  // namespace viscache
