#include "viscache/scene/subdivide.h"

#include <fmt/format.h>

#include <limits>
#include <unordered_map>
#include <vector>

#include "viscache/scene/light_factory.h"
#include "viscache/util/error.h"
#include "viscache/util/memory.h"

namespace viscache {

namespace {

/// Bytes per triangle of a subdivided scene while it is built: indices (12), about half a
/// vertex (positions, normals, uvs: 16), Embree's copy of both (28), its BVH with the build's
/// temporaries (about 100), and the edge map of the last level (about 48).
constexpr double kBytesPerTriangle = 204.0;

/// A mesh without uvs is parameterised per triangle ((0,0), (1,0), (1,1) at its corners, as
/// pbrt does): give every triangle its own corners with those uvs, so that its four children
/// carry the parameterisation on instead of starting their own.
void unweldDefaultUvs(TriangleMesh& m) {
    const size_t triangles = m.triangleCount();
    std::vector<Vec3> positions, normals;
    std::vector<Vec2> uvs;
    positions.reserve(3 * triangles);
    uvs.reserve(3 * triangles);
    if (!m.normals.empty()) normals.reserve(3 * triangles);
    for (size_t t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = m.indices[3 * t + size_t(k)];
            positions.push_back(m.positions[v]);
            if (!m.normals.empty()) normals.push_back(m.normals[v]);
            uvs.push_back(kDefaultTriangleUvs[k]);
            m.indices[3 * t + size_t(k)] = uint32_t(3 * t + size_t(k));
        }
    m.positions.swap(positions);
    m.normals.swap(normals);
    m.uvs.swap(uvs);
}

/// One level: every triangle (a, b, c) becomes (a, ab, ca), (ab, b, bc), (ca, bc, c) and
/// (ab, bc, ca), the midpoints shared along each edge.
void subdivideOnce(TriangleMesh& m) {
    const size_t triangles = m.triangleCount();
    std::unordered_map<uint64_t, uint32_t> midpoints;
    midpoints.reserve(triangles * 3 / 2 + 1);
    auto midpoint = [&](uint32_t a, uint32_t b) {
        const uint64_t key = a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
        const auto [it, fresh] = midpoints.try_emplace(key, uint32_t(m.positions.size()));
        if (fresh) {
            const Vec3 p = (m.positions[a] + m.positions[b]) * 0.5f;
            m.positions.push_back(p);
            if (!m.normals.empty()) {
                const Vec3 n = (m.normals[a] + m.normals[b]) * 0.5f;
                m.normals.push_back(n);
            }
            if (!m.uvs.empty()) {
                const Vec2 uv = (m.uvs[a] + m.uvs[b]) * 0.5f;
                m.uvs.push_back(uv);
            }
        }
        return it->second;
    };
    std::vector<uint32_t> indices;
    indices.reserve(12 * triangles);
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        for (uint32_t v : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) indices.push_back(v);
    }
    m.indices.swap(indices);
}

}  // namespace

uint64_t subdividedTriangles(const Scene& scene, int levels) {
    uint64_t total = scene.triangleCount();
    for (int k = 0; k < levels && total < (uint64_t(1) << 62); ++k) total *= 4;
    return total;
}

double subdivisionBytes(const Scene& scene, int levels) {
    return double(subdividedTriangles(scene, levels)) * kBytesPerTriangle;
}

void subdivideScene(Scene& scene, int levels) {
    if (levels <= 0) return;
    if (levels > 15) throw Error(fmt::format("--subdivide {}: at most 15 levels", levels));
    // Refused before anything is allocated: each mesh's indices, and the whole scene's memory.
    constexpr uint64_t kMostPerMesh = std::numeric_limits<uint32_t>::max() / 3;
    for (const TriangleMesh& m : scene.meshes) {
        const uint64_t after = uint64_t(m.triangleCount()) << (2 * levels);
        if (after > kMostPerMesh)
            throw Error(
                fmt::format("--subdivide {}: mesh {} would have {} triangles, more than "
                            "one mesh can index ({})",
                            levels, m.name, after, kMostPerMesh));
    }
    requireMemory(
        subdivisionBytes(scene, levels),
        fmt::format("--subdivide {}: {} triangles", levels, subdividedTriangles(scene, levels)));
    for (TriangleMesh& m : scene.meshes) {
        if (m.triangleCount() == 0) continue;
        if (m.uvs.empty()) unweldDefaultUvs(m);
        for (int k = 0; k < levels; ++k) subdivideOnce(m);
        if (m.lightId == kInvalidId) continue;
        if (std::unique_ptr<Light> light = makeAreaLight(m))
            scene.lights[m.lightId] = std::move(light);
    }
}

}  // namespace viscache
