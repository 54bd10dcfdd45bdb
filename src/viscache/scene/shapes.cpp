#include "viscache/scene/shapes.h"

#include <fmt/format.h>

#include <cmath>

namespace viscache {

namespace {

SourceLocation whereIs(const ParamSet& params, const std::string& name) {
    const Param* p = params.find(name);
    return p ? p->location : params.location;
}

}  // namespace

TriangleMesh makeTriangleMesh(const ParamSet& params) {
    TriangleMesh mesh;
    mesh.positions = params.getPoints("P");
    if (mesh.positions.empty())
        throw Error(whereIs(params, "P"), "trianglemesh needs a non-empty \"point P\"");
    size_t nv = mesh.positions.size();

    std::vector<int> indices = params.getInts("indices");
    if (indices.empty()) {
        // pbrt allows omitting the indices of a single triangle.
        if (nv != 3 || params.has("indices"))
            throw Error(whereIs(params, "indices"), "trianglemesh needs \"integer indices\"");
        indices = {0, 1, 2};
    }
    if (indices.size() % 3 != 0)
        throw Error(whereIs(params, "indices"),
                    fmt::format("trianglemesh 'indices' holds {} values, not a multiple of 3",
                                indices.size()));
    mesh.indices.reserve(indices.size());
    for (int i : indices) {
        if (i < 0 || size_t(i) >= nv)
            throw Error(whereIs(params, "indices"),
                        fmt::format("trianglemesh index {} out of range ({} vertices in P)", i, nv));
        mesh.indices.push_back(uint32_t(i));
    }

    mesh.normals = params.getNormals("N");
    if (!mesh.normals.empty() && mesh.normals.size() != nv)
        throw Error(whereIs(params, "N"),
                    fmt::format("trianglemesh has {} normals in N but {} points in P",
                                mesh.normals.size(), nv));

    // pbrt-v3 writes "float uv" (or "float st") as a flat list; pbrt-v4 writes "point2 uv".
    for (const char* name : {"uv", "st"}) {
        const Param* p = params.find(name);
        if (!p) continue;
        if (p->type != "float" && p->type != "point2")
            throw Error(p->location, fmt::format("parameter '{}' has type '{}', expected 'float' "
                                                 "or 'point2'", name, p->type));
        p->used = true;
        if (!mesh.uvs.empty()) continue;  // "uv" wins over "st"
        if (p->numbers.size() != 2 * nv)
            throw Error(p->location,
                        fmt::format("trianglemesh has {} values in '{}' but needs 2 per point "
                                    "({} points in P)", p->numbers.size(), name, nv));
        mesh.uvs.resize(nv);
        for (size_t i = 0; i < nv; ++i)
            mesh.uvs[i] = Vec2(float(p->numbers[2 * i]), float(p->numbers[2 * i + 1]));
    }
    // Tangents and face indices do not change what we render; read them silently.
    for (const char* name : {"S", "faceIndices"})
        if (const Param* p = params.find(name)) p->used = true;
    return mesh;
}

TriangleMesh fromPly(PlyMesh&& ply) {
    TriangleMesh mesh;
    mesh.positions = std::move(ply.positions);
    mesh.normals = std::move(ply.normals);
    mesh.uvs = std::move(ply.uvs);
    mesh.indices = std::move(ply.indices);
    return mesh;
}

TriangleMesh tessellateSphere(float radius, int nPhi, int nTheta) {
    TriangleMesh mesh;
    // Rings from z = -r (v = 0, theta = pi) to z = +r (v = 1, theta = 0), as pbrt's
    // parameterisation; the seam column is duplicated so uv stays continuous.
    for (int j = 0; j <= nTheta; ++j) {
        float v = float(j) / float(nTheta);
        float theta = kPi * (1.0f - v);
        float sinT = std::sin(theta), cosT = std::cos(theta);
        for (int i = 0; i <= nPhi; ++i) {
            float u = float(i) / float(nPhi);
            float phi = 2.0f * kPi * u;
            Vec3 n(sinT * std::cos(phi), sinT * std::sin(phi), cosT);
            if (j == 0 || j == nTheta) n = Vec3(0, 0, j == 0 ? -1.0f : 1.0f);
            mesh.positions.push_back(n * radius);
            mesh.normals.push_back(n);
            mesh.uvs.emplace_back(u, v);
        }
    }
    auto at = [&](int i, int j) { return uint32_t(j * (nPhi + 1) + i); };
    for (int j = 0; j < nTheta; ++j)
        for (int i = 0; i < nPhi; ++i) {
            // Going up in z with phi increasing counter-clockwise about +z, (a, b, d) winds
            // counter-clockwise seen from outside. Pole rows would give zero-area triangles.
            uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (j != 0) mesh.indices.insert(mesh.indices.end(), {a, b, d});
            if (j != nTheta - 1) mesh.indices.insert(mesh.indices.end(), {b, c, d});
        }
    return mesh;
}

void transformMesh(TriangleMesh& mesh, const Transform& toWorld) {
    bool identity = toWorld.isIdentity();
    if (!identity)
        for (Vec3& p : mesh.positions) p = toWorld.applyPoint(p);
    // Normals are renormalised even under the identity: files do not always store unit ones.
    for (Vec3& n : mesh.normals) {
        Vec3 w = identity ? n : toWorld.applyNormal(n);
        float len = length(w);
        n = len > 0 ? w / len : w;
    }
}

}  // namespace viscache
