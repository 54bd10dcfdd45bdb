// The API's Scene: loading (file or built-in), subdivision, the BVH and the camera.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "viscache/analysis/ray_workload.h"
#include "viscache/api/handles.h"
#include "viscache/render/film.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/scene/subdivide.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/memory.h"
#include "viscache/util/simd.h"

namespace viscache::api {

namespace {

/// Film sides beyond this are a typo, not a render (the command line's --res limit).
constexpr int kMaxSide = 16384;

std::shared_ptr<const Scene::Impl> openScene(viscache::Scene loaded, const SceneOptions& o) {
    if (o.subdivide < 0) throw Error(fmt::format("subdivide {}: must be 0 or more", o.subdivide));
    if ((o.width == 0) != (o.height == 0) || o.width < 0 || o.height < 0 || o.width > kMaxSide ||
        o.height > kMaxSide)
        throw Error(
            fmt::format("image size {}x{}: give both sides, from 1 to {} (or both 0 for "
                        "the scene's)",
                        o.width, o.height, kMaxSide));
    auto impl = std::make_shared<Scene::Impl>();
    impl->scene = std::move(loaded);
    if (o.subdivide > 0) subdivideScene(impl->scene, o.subdivide);
    const int width = o.width > 0 ? o.width : impl->scene.width;
    const int height = o.height > 0 ? o.height : impl->scene.height;
    requireFilmMemory(width, height, impl->scene.source);
    impl->accel = std::make_unique<EmbreeScene>(impl->scene);
    impl->camera = std::make_unique<PerspectiveCamera>(impl->scene.camera, width, height);
    return impl;
}

}  // namespace

std::string version() { return VISCACHE_VERSION; }

std::string simdTarget() { return viscache::simdTarget(); }

void setQuiet(bool quiet) { viscache::setQuiet(quiet); }

Scene Scene::load(const std::string& path, const SceneOptions& options) {
    LoadOptions load;
    load.ignoreMissing = options.ignoreMissing;
    return Scene(openScene(loadScene(path, load), options));
}

Scene Scene::cornellBox(const SceneOptions& options) {
    return Scene(openScene(makeCornellBox(), options));
}

int Scene::width() const { return m_impl->camera->width(); }
int Scene::height() const { return m_impl->camera->height(); }
size_t Scene::triangles() const { return m_impl->scene.triangleCount(); }
int Scene::pixelSamples() const { return m_impl->scene.pixelSamples; }
int Scene::maxDepth() const { return m_impl->scene.maxDepth; }
const std::string& Scene::source() const { return m_impl->scene.source; }

void exactVisibility(const Scene& scene, const float* a, const float* b, size_t count, float* out,
                     const float* aNormals, const float* bNormals) {
    const EmbreeScene& accel = *scene.impl().accel;
    auto at = [](const float* xyz, size_t i) {
        return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    };
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        Vec3 from = at(a, i), to = at(b, i);
        // Each end lifted off its surface towards the other, as `bench visibility` does.
        if (aNormals) from = accel.offsetOrigin(from, at(aNormals, i), to - from);
        if (bNormals) to = accel.offsetOrigin(to, at(bNormals, i), from - to);
        const Vec3 d = to - from;
        const float len = length(d);
        // Without normals the segment stops epsilon short of both points.
        const float margin = aNormals && bNormals ? 0.0f : accel.epsilon();
        out[i] = len > 2 * margin && accel.occluded(Ray{from, d / len, margin, len - margin})
                     ? 0.0f
                     : 1.0f;
    });
}

SurfacePoints cameraPathPoints(const Scene& scene, size_t count, uint64_t seed) {
    // 24 bytes per point, and the path vertices they come from: refused past physical memory.
    requireMemory(count * (sizeof(PathVertex) + 6 * sizeof(float)), "camera path points");
    const std::vector<PathVertex> vertices =
        makeCameraPathVertices(*scene.impl().accel, *scene.impl().camera, count, seed);
    SurfacePoints s;
    s.points.reserve(3 * vertices.size());
    s.normals.reserve(3 * vertices.size());
    for (const PathVertex& v : vertices) {
        s.points.insert(s.points.end(), {v.p.x, v.p.y, v.p.z});
        s.normals.insert(s.normals.end(), {v.n.x, v.n.y, v.n.z});
    }
    return s;
}

}  // namespace viscache::api
