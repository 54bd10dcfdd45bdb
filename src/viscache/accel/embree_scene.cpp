#include "viscache/accel/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <vector>

#include "viscache/util/error.h"

namespace viscache {

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::atomic<int64_t> bytes{0};  // what Embree holds for the scene (its memory monitor)
};

namespace {

void errorCallback(void*, RTCError code, const char* message) {
    // Device errors are programming errors or out-of-memory; they surface as exceptions
    // from the constructor through rtcGetDeviceError below.
    (void)code;
    (void)message;
}

/// The context of a ray stream: `coherent` lets Embree trace it in packets.
RTCIntersectContext streamContext(bool coherent) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
}

RTCRay toRtcRay(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.dir_x = ray.dir.x;
    r.dir_y = ray.dir.y;
    r.dir_z = ray.dir.z;
    r.tnear = ray.tMin;
    r.tfar = ray.tMax;
    r.time = 0.0f;
    r.mask = 0xffffffffu;
    r.id = 0;
    r.flags = 0;
    return r;
}

RTCRayHit toRtcRayHit(const Ray& ray) {
    RTCRayHit rh;
    rh.ray = toRtcRay(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene) : m_impl(std::make_unique<Impl>()), m_scene(scene) {
    m_impl->device = rtcNewDevice(nullptr);
    if (!m_impl->device) throw Error("Embree: could not create a device");
    rtcSetDeviceErrorFunction(m_impl->device, errorCallback, nullptr);
    rtcSetDeviceMemoryMonitorFunction(
        m_impl->device,
        [](void* user, ssize_t bytes, bool) {
            static_cast<Impl*>(user)->bytes.fetch_add(int64_t(bytes), std::memory_order_relaxed);
            return true;
        },
        m_impl.get());
    m_impl->scene = rtcNewScene(m_impl->device);
    rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);

    scene.bounds(m_lo, m_hi);
    float extent = std::max({m_hi.x - m_lo.x, m_hi.y - m_lo.y, m_hi.z - m_lo.z, 1e-3f});
    float magnitude = std::max({std::abs(m_lo.x), std::abs(m_lo.y), std::abs(m_lo.z),
                                std::abs(m_hi.x), std::abs(m_hi.y), std::abs(m_hi.z)});
    // Large enough to escape float rounding of positions far from the origin, small enough
    // not to skip thin geometry (bedroom's books are a few mm thick in a 5 m room).
    m_epsilon = std::max(1e-5f * extent, 2e-6f * magnitude);

    for (size_t id = 0; id < scene.meshes.size(); ++id) {
        const TriangleMesh& mesh = scene.meshes[id];
        RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Embree reads 16 bytes per vertex: the buffer is padded by one float at the end.
        auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
            mesh.positions.size() + 1));
        std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(Vec3));
        vertices[3 * mesh.positions.size()] = 0.0f;
        auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t),
            mesh.triangleCount()));
        std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
        rtcCommitGeometry(geom);
        // Geometry ids equal mesh indices: attach in order with explicit ids.
        rtcAttachGeometryByID(m_impl->scene, geom, unsigned(id));
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(m_impl->scene);
    if (RTCError err = rtcGetDeviceError(m_impl->device); err != RTC_ERROR_NONE)
        throw Error("Embree: building the scene failed (error " + std::to_string(int(err)) +
                    "; out of memory?)");
}

EmbreeScene::~EmbreeScene() {
    if (m_impl->scene) rtcReleaseScene(m_impl->scene);
    if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

size_t EmbreeScene::embreeBytes() const {
    return size_t(std::max<int64_t>(0, m_impl->bytes.load(std::memory_order_relaxed)));
}

void EmbreeScene::fillHit(uint32_t meshId, uint32_t primId, Vec2 bary, float t,
                          SurfaceHit* hit) const {
    const TriangleMesh& mesh = m_scene.meshes[meshId];
    uint32_t i0 = mesh.indices[3 * primId], i1 = mesh.indices[3 * primId + 1],
             i2 = mesh.indices[3 * primId + 2];
    float b1 = bary.x, b2 = bary.y, b0 = 1.0f - b1 - b2;
    const Vec3 &p0 = mesh.positions[i0], &p1 = mesh.positions[i1], &p2 = mesh.positions[i2];
    hit->t = t;
    hit->p = p0 * b0 + p1 * b1 + p2 * b2;
    Vec3 ng = cross(p1 - p0, p2 - p0);
    float len = length(ng);
    hit->ng = len > 0 ? ng / len : Vec3(0, 0, 1);
    shadingAt(meshId, primId, bary, &hit->ns, &hit->uv);
    hit->meshId = meshId;
    hit->primId = primId;
    hit->materialId = mesh.materialId;
    hit->lightId = mesh.lightId;
    // Every field: integrators reuse their hit arrays, which may hold a cache's vertex.
    hit->approximate = false;
}

void EmbreeScene::prefetchAttributes(uint32_t meshId, uint32_t primId) const {
    const TriangleMesh& mesh = m_scene.meshes[meshId];
    const uint32_t* idx = &mesh.indices[3 * size_t(primId)];
    for (int k = 0; k < 3; ++k) {
        __builtin_prefetch(&mesh.positions[idx[k]]);
        if (!mesh.normals.empty()) __builtin_prefetch(&mesh.normals[idx[k]]);
        if (!mesh.uvs.empty()) __builtin_prefetch(&mesh.uvs[idx[k]]);
    }
}

void EmbreeScene::shadingAt(uint32_t meshId, uint32_t primId, Vec2 bary, Vec3* ns,
                            Vec2* uv) const {
    const TriangleMesh& mesh = m_scene.meshes[meshId];
    const uint32_t* idx = &mesh.indices[3 * size_t(primId)];
    float b1 = bary.x, b2 = bary.y, b0 = 1.0f - b1 - b2;
    Vec3 n;
    if (!mesh.normals.empty())
        n = mesh.normals[idx[0]] * b0 + mesh.normals[idx[1]] * b1 + mesh.normals[idx[2]] * b2;
    float len = length(n);
    if (!(len > 0.0f) || !std::isfinite(len)) {
        const Vec3 &p0 = mesh.positions[idx[0]], &p1 = mesh.positions[idx[1]],
                   &p2 = mesh.positions[idx[2]];
        n = cross(p1 - p0, p2 - p0);
        len = length(n);
    }
    *ns = len > 0.0f ? n / len : Vec3(0, 0, 1);
    // Without uvs, kDefaultTriangleUvs (mesh.h) interpolated: b0 (0,0) + b1 (1,0) + b2 (1,1).
    *uv = mesh.uvs.empty() ? Vec2(b1 + b2, b2)
                           : mesh.uvs[idx[0]] * b0 + mesh.uvs[idx[1]] * b1 + mesh.uvs[idx[2]] * b2;
}

bool EmbreeScene::intersect(const Ray& ray, SurfaceHit* hit) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = toRtcRayHit(ray);
    rtcIntersect1(m_impl->scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    fillHit(rh.hit.geomID, rh.hit.primID, Vec2(rh.hit.u, rh.hit.v), rh.ray.tfar, hit);
    return true;
}

bool EmbreeScene::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r = toRtcRay(ray);
    rtcOccluded1(m_impl->scene, &context, &r);
    return r.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

void EmbreeScene::occludedStream(const Ray* rays, size_t count, bool* blocked,
                                 bool coherent) const {
    constexpr size_t kChunk = 256;
    RTCRay buffer[kChunk];
    RTCIntersectContext context = streamContext(coherent);
    for (size_t begin = 0; begin < count; begin += kChunk) {
        size_t n = std::min(kChunk, count - begin);
        for (size_t i = 0; i < n; ++i) buffer[i] = toRtcRay(rays[begin + i]);
        rtcOccluded1M(m_impl->scene, &context, buffer, unsigned(n), sizeof(RTCRay));
        for (size_t i = 0; i < n; ++i) blocked[begin + i] = buffer[i].tfar < 0.0f;
    }
}

void EmbreeScene::intersectDistances(const Ray* rays, size_t count, float* t, uint32_t* meshId,
                                     uint32_t* primId, Vec2* bary, bool coherent) const {
    constexpr size_t kChunk = 256;
    RTCRayHit buffer[kChunk];
    RTCIntersectContext context = streamContext(coherent);
    for (size_t begin = 0; begin < count; begin += kChunk) {
        size_t n = std::min(kChunk, count - begin);
        for (size_t i = 0; i < n; ++i) buffer[i] = toRtcRayHit(rays[begin + i]);
        rtcIntersect1M(m_impl->scene, &context, buffer, unsigned(n), sizeof(RTCRayHit));
        for (size_t i = 0; i < n; ++i) {
            const RTCRayHit& rh = buffer[i];
            bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
            t[begin + i] = hit ? rh.ray.tfar : kInfinity;
            if (meshId) meshId[begin + i] = hit ? rh.hit.geomID : kInvalidId;
            if (primId) primId[begin + i] = hit ? rh.hit.primID : kInvalidId;
            if (bary) bary[begin + i] = Vec2(rh.hit.u, rh.hit.v);
        }
    }
}

void EmbreeScene::intersectStream(const Ray* rays, size_t count, SurfaceHit* hits, bool* found,
                                  bool coherent) const {
    constexpr size_t kChunk = 256;
    float t[kChunk];
    uint32_t mesh[kChunk], prim[kChunk];
    Vec2 bary[kChunk];
    for (size_t begin = 0; begin < count; begin += kChunk) {
        size_t n = std::min(kChunk, count - begin);
        intersectDistances(rays + begin, n, t, mesh, prim, bary, coherent);
        // The hits' triangles are in the meshes' own arrays, which Embree's traversal did
        // not touch: request every triangle's indices, then its vertices' attributes, in
        // loops of their own, so that the misses of the chunk overlap instead of stalling
        // fillHit one triangle at a time.
        for (size_t i = 0; i < n; ++i)
            if (mesh[i] != kInvalidId)
                __builtin_prefetch(&m_scene.meshes[mesh[i]].indices[3 * size_t(prim[i])]);
        for (size_t i = 0; i < n; ++i)
            if (mesh[i] != kInvalidId) prefetchAttributes(mesh[i], prim[i]);
        for (size_t i = 0; i < n; ++i) {
            found[begin + i] = mesh[i] != kInvalidId;
            if (found[begin + i]) fillHit(mesh[i], prim[i], bary[i], t[i], &hits[begin + i]);
        }
    }
}

}  // namespace viscache
