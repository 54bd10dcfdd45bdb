#pragma once
// The ray tracing kernel: the only part of viscache that talks to Embree (rtc* calls live in
// embree_scene.cpp alone, as Mitsuba 3 does, so a move to Embree 4 touches one file).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "viscache/scene/camera.h"
#include "viscache/scene/scene.h"

namespace viscache {

/// Everything an integrator needs from a closest hit.
struct SurfaceHit {
    float t = kInfinity;  ///< ray parameter of the hit
    Vec3 p;               ///< position (from barycentrics, more precise than o + t d)
    Vec3 ng;              ///< unit geometric normal, from the triangle winding (not flipped)
    Vec3 ns;              ///< unit interpolated shading normal (= ng without vertex normals)
    Vec2 uv;              ///< interpolated texture coordinates (pbrt's default without uvs)
    uint32_t meshId = kInvalidId;
    uint32_t primId = kInvalidId;      ///< triangle index within the mesh
    uint32_t materialId = kInvalidId;  ///< Scene::materials index (kInvalidId: none)
    uint32_t lightId = kInvalidId;     ///< Scene::lights index if the mesh emits
    /// Placed by a cache from what a record saw, not where an exact ray finds it: off the
    /// true surface by up to the cache's parallax.
    bool approximate = false;
};

/// One Embree 3 scene holding every mesh of a Scene as native triangles (the fast kernels).
class EmbreeScene {
public:
    /// Builds the BVH. `scene` must outlive this object (hits refer to its meshes).
    explicit EmbreeScene(const Scene& scene);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Closest hit along `ray` within (tMin, tMax); false if it escapes.
    bool intersect(const Ray& ray, SurfaceHit* hit) const;
    /// True if anything blocks the segment origin + t dir, t in (tMin, tMax).
    bool occluded(const Ray& ray) const;
    /// occluded() for `count` rays traced together as a stream: blocked[i] for rays[i]
    /// (`coherent`: as for intersectStream; a tile's shadow rays towards one point are).
    void occludedStream(const Ray* rays, size_t count, bool* blocked, bool coherent) const;

    /// Closest hits of `count` rays traced together as a stream (`coherent`: rays share an
    /// origin or direction, e.g. one paraboloid map; Embree then uses packet traversal).
    /// found[i] tells whether rays[i] hit; hits[i] is filled only then.
    void intersectStream(const Ray* rays, size_t count, SurfaceHit* hits, bool* found,
                         bool coherent) const;
    /// Only the hit distance of each ray (kInfinity if it escapes) and its primitive: the
    /// cheapest query, used where the caller fills attributes lazily.
    void intersectDistances(const Ray* rays, size_t count, float* t, uint32_t* meshId,
                            uint32_t* primId, Vec2* barycentrics, bool coherent) const;

    /// Requests the vertex attributes that fillHit and shadingAt will read for a triangle
    /// (reads its indices: prefetch those first where they may be cold).
    void prefetchAttributes(uint32_t meshId, uint32_t primId) const;
    /// Completes a hit from its mesh, triangle and barycentrics (Embree's u, v).
    void fillHit(uint32_t meshId, uint32_t primId, Vec2 barycentrics, float t,
                 SurfaceHit* hit) const;

    /// The shading attributes alone (unit shading normal and uv) of a hit: what a cache
    /// texel stores, without the position and geometric normal fillHit also computes.
    void shadingAt(uint32_t meshId, uint32_t primId, Vec2 barycentrics, Vec3* ns, Vec2* uv) const;

    /// A distance small against the scene's size, for offsetting ray origins off surfaces.
    float epsilon() const { return m_epsilon; }
    /// Origin for a ray leaving the surface at `p` (normal `ng`) in direction `dir`.
    Vec3 offsetOrigin(Vec3 p, Vec3 ng, Vec3 dir) const {
        return p + ng * (dot(ng, dir) >= 0 ? m_epsilon : -m_epsilon);
    }
    /// Shadow ray from the surface at `p` (normal `ng`) towards the point `distance` along
    /// unit `dir` (kInfinity: a direction only), stopping `relativeMargin` of the way and
    /// epsilon() short of it. The ray is aimed from its offset origin at the point itself,
    /// not along `dir`: offset sideways, a ray along `dir` would meet the target's surface
    /// epsilon() / cos earlier, and at a grazing cosine that is inside the margin, so a
    /// light quad seen at a grazing angle would shadow its own sample.
    Ray shadowRay(Vec3 p, Vec3 ng, Vec3 dir, float distance, float relativeMargin = 1e-4f) const {
        const Vec3 origin = offsetOrigin(p, ng, dir);
        if (!std::isfinite(distance)) return Ray{origin, dir, 0.0f, kInfinity};
        const Vec3 toTarget = p + dir * distance - origin;
        const float length = viscache::length(toTarget);
        if (!(length > 0.0f)) return Ray{origin, dir, 0.0f, 0.0f};
        return Ray{origin, toTarget / length, 0.0f,
                   length * (1.0f - relativeMargin) - m_epsilon};
    }
    /// True if nothing lies between the surface points `a` and `b` (normals `aN`, `bN`): each
    /// end is lifted off its surface on the side facing the other. An end without a normal
    /// (zero) is not lifted; the segment stops epsilon() short of it instead.
    bool visibleBetween(Vec3 a, Vec3 aN, Vec3 b, Vec3 bN) const {
        const Vec3 from = offsetOrigin(a, aN, b - a), to = offsetOrigin(b, bN, a - b);
        const Vec3 d = to - from;
        const float len = viscache::length(d);
        const float tMin = aN == Vec3() ? m_epsilon : 0.0f;
        const float tMax = bN == Vec3() ? len - m_epsilon : len;
        return !(tMax > tMin) || !occluded(Ray{from, d / len, tMin, tMax});
    }
    const Scene& scene() const { return m_scene; }
    /// Bytes Embree holds for this scene now: its BVH and its copies of the meshes.
    size_t embreeBytes() const;
    Vec3 boundsMin() const { return m_lo; }
    Vec3 boundsMax() const { return m_hi; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    const Scene& m_scene;
    float m_epsilon = 1e-4f;
    Vec3 m_lo, m_hi;
};

}  // namespace viscache
