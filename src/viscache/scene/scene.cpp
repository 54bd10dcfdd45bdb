#include "viscache/scene/scene.h"

namespace viscache {

void Scene::bounds(Vec3& lo, Vec3& hi) const {
    lo = Vec3(kInfinity, kInfinity, kInfinity);
    hi = -lo;
    for (const TriangleMesh& m : meshes)
        for (const Vec3& p : m.positions) {
            lo = min(lo, p);
            hi = max(hi, p);
        }
    if (lo.x > hi.x) lo = hi = Vec3();
}

size_t Scene::triangleCount() const {
    size_t n = 0;
    for (const TriangleMesh& m : meshes) n += m.triangleCount();
    return n;
}

void Scene::finalize() {
    Vec3 lo, hi;
    bounds(lo, hi);
    for (auto& light : lights) light->preprocess(lo, hi);
}

}  // namespace viscache
