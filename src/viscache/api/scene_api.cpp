// The API's Scene: loading (file or built-in), subdivision, the BVH and the camera.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "viscache/analysis/ray_workload.h"
#include "viscache/api/handles.h"
#include "viscache/render/film.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/memory.h"
#include "viscache/util/simd.h"

namespace viscache::api {

namespace {

std::shared_ptr<const Scene::Impl> openScene(const std::string& path, const SceneOptions& o) {
    if (o.subdivide < 0) throw Error(fmt::format("subdivide {}: must be 0 or more", o.subdivide));
    checkImageSize(o.width, o.height);
    SceneSetupOptions setup;
    setup.ignoreMissing = o.ignoreMissing;
    setup.subdivide = o.subdivide;
    setup.width = o.width;
    setup.height = o.height;
    auto impl = std::make_shared<Scene::Impl>();
    viscache::openScene(path, setup, impl.get());
    return impl;
}

}  // namespace

void checkImageSize(int width, int height) {
    if ((width == 0) != (height == 0) || width < 0 || height < 0 || width > kMaxImageSide ||
        height > kMaxImageSide)
        throw Error(
            fmt::format("image size {}x{}: give both sides, from 1 to {} (or both 0 for "
                        "the scene's)",
                        width, height, kMaxImageSide));
}

std::string version() { return VISCACHE_VERSION; }

std::string simdTarget() { return viscache::simdTarget(); }

void setQuiet(bool quiet) { viscache::setQuiet(quiet); }

Scene Scene::load(const std::string& path, const SceneOptions& options) {
    if (path.empty())
        throw Error("Scene::load: no path given (Scene::cornellBox is the built-in scene)");
    return Scene(openScene(path, options));
}

Scene Scene::cornellBox(const SceneOptions& options) { return Scene(openScene("", options)); }

int Scene::width() const { return m_impl->camera->width(); }
int Scene::height() const { return m_impl->camera->height(); }
size_t Scene::triangles() const { return m_impl->scene.triangleCount(); }
int Scene::pixelSamples() const { return m_impl->scene.pixelSamples; }
int Scene::maxDepth() const { return m_impl->scene.maxDepth; }
const std::string& Scene::source() const { return m_impl->scene.source; }

void exactVisibility(const Scene& scene, const float* a, const float* b, size_t count, float* out,
                     const float* aNormals, const float* bNormals) {
    const EmbreeScene& accel = *scene.impl().accel;
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        out[i] = accel.visibleBetween(pointAt(a, i), normalAt(aNormals, i), pointAt(b, i),
                                      normalAt(bNormals, i))
                     ? 1.0f
                     : 0.0f;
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
