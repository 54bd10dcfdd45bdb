#include "viscache/render/uv_footprint.h"

#include <cmath>

namespace viscache {

namespace {

/// Where the ray origin + t dir meets the plane through p with normal n; false if it does not
/// (parallel, or behind the origin).
bool meetPlane(Vec3 p, Vec3 n, Vec3 origin, Vec3 dir, Vec3* at) {
    const float denom = dot(n, dir);
    const float t = dot(n, p - origin) / denom;
    if (!std::isfinite(t) || !(t > 0)) return false;
    *at = origin + dir * t;
    return true;
}

}  // namespace

TexCoord uvFootprint(const Scene& scene, const SurfaceHit& hit, Vec3 origin, Vec3 dirDx,
                     Vec3 dirDy) {
    const TexCoord none(hit.uv);
    if (hit.meshId >= scene.meshes.size()) return none;
    const TriangleMesh& mesh = scene.meshes[hit.meshId];
    if (3 * size_t(hit.primId) + 2 >= mesh.indices.size()) return none;
    const uint32_t* idx = &mesh.indices[3 * size_t(hit.primId)];
    const Vec2 uv0 = mesh.cornerUv(idx, 0), uv1 = mesh.cornerUv(idx, 1),
               uv2 = mesh.cornerUv(idx, 2);
    const Vec3 dp02 = mesh.positions[idx[0]] - mesh.positions[idx[2]];
    const Vec3 dp12 = mesh.positions[idx[1]] - mesh.positions[idx[2]];
    const Vec2 duv02 = uv0 - uv2, duv12 = uv1 - uv2;
    const float det = duv02.x * duv12.y - duv02.y * duv12.x;
    if (!(std::abs(det) > 1e-12f)) return none;
    const Vec3 dpdu = (dp02 * duv12.y - dp12 * duv02.y) / det;
    const Vec3 dpdv = (dp12 * duv02.x - dp02 * duv12.x) / det;

    Vec3 px, py;
    if (!meetPlane(hit.p, hit.ng, origin, dirDx, &px) ||
        !meetPlane(hit.p, hit.ng, origin, dirDy, &py))
        return none;
    const Vec3 dpdx = px - hit.p, dpdy = py - hit.p;
    // dp = dpdu du + dpdv dv, solved on the two axes the normal leans least towards.
    const Vec3 an(std::abs(hit.ng.x), std::abs(hit.ng.y), std::abs(hit.ng.z));
    int a = 1, b = 2;
    if (an.x < an.y || an.x < an.z) {
        if (an.y > an.z)
            a = 0, b = 2;
        else
            a = 0, b = 1;
    }
    const float m00 = dpdu[a], m01 = dpdv[a], m10 = dpdu[b], m11 = dpdv[b];
    const float mdet = m00 * m11 - m01 * m10;
    if (!(std::abs(mdet) > 1e-20f)) return none;
    auto solve = [&](Vec3 d) {
        const Vec2 r((m11 * d[a] - m01 * d[b]) / mdet, (m00 * d[b] - m10 * d[a]) / mdet);
        return std::isfinite(r.x) && std::isfinite(r.y) ? r : Vec2(0, 0);
    };
    return TexCoord(hit.uv, solve(dpdx), solve(dpdy));
}

TexCoord textureLookupPoint(const Scene& scene, const PerspectiveCamera& camera, float spacing,
                            const SurfaceHit& hit, const Material& material,
                            const Vec2* cameraRaster) {
    if (!material.filtersFootprint() || !(spacing > 0)) return TexCoord(hit.uv);
    // The neighbours leave the camera, also where the path passed surfaces without material.
    Vec3 dirs[2];
    if (cameraRaster) {
        dirs[0] = camera.generateRay(cameraRaster->x + spacing, cameraRaster->y).dir;
        dirs[1] = camera.generateRay(cameraRaster->x, cameraRaster->y + spacing).dir;
    } else if (hit.primId != kInvalidId) {
        camera.approximateNeighbours(hit.p, spacing, dirs);
    } else {
        return TexCoord(hit.uv);
    }
    return uvFootprint(scene, hit, camera.position(), dirs[0], dirs[1]);
}

}  // namespace viscache
