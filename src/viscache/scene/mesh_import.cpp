#include "viscache/scene/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

#include "viscache/scene/light_factory.h"
#include "viscache/scene/material_factory.h"

namespace viscache {

CameraDesc frameBounds(Vec3 lo, Vec3 hi, float fovDegrees) {
    Vec3 center = (lo + hi) * 0.5f;
    float radius = 0.5f * distance(lo, hi);
    if (!(radius > 0)) radius = 1.0f;  // a single point still gets a usable view
    // 45 degrees of azimuth and 30 of elevation: the classic three-quarter view.
    Vec3 dir(0.6123724f, 0.5f, 0.6123724f);
    float halfFov = 0.5f * fovDegrees * kPi / 180.0f;
    // The bounding sphere touches the cone of the shorter axis at this distance; 5% margin.
    float dist = 1.05f * radius / std::sin(halfFov);
    CameraDesc cam;
    cam.fovDegrees = fovDegrees;
    cam.cameraToWorld = Transform::lookAt(center + dir * dist, center, Vec3(0, 1, 0)).inverse();
    return cam;
}

Scene importMesh(const std::string& path, const LoadOptions& options) {
    if (!std::filesystem::exists(path)) throw MissingFileError(SourceLocation{path, 0, 0}, path);
    Assimp::Importer importer;
    const aiScene* ai = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                  aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
    if (!ai || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !ai->mRootNode)
        throw Error(SourceLocation{path, 0, 0},
                    fmt::format("cannot import mesh: {}", importer.GetErrorString()));

    Scene scene;
    scene.source = path;
    LoadContext ctx;
    ctx.directory = std::filesystem::path(path).parent_path().string();
    ctx.ignoreMissing = options.ignoreMissing;
    ctx.location = SourceLocation{path, 0, 0};
    scene.materials.push_back(makeMaterial("matte", ParamSet{}, NamedTextures{}, ctx));

    for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
        const aiMesh* src = ai->mMeshes[m];
        TriangleMesh mesh;
        mesh.name = fmt::format("{}:{}", path, src->mName.length ? src->mName.C_Str() : std::to_string(m));
        mesh.materialId = 0;
        mesh.positions.reserve(src->mNumVertices);
        for (unsigned i = 0; i < src->mNumVertices; ++i)
            mesh.positions.emplace_back(src->mVertices[i].x, src->mVertices[i].y, src->mVertices[i].z);
        if (src->mNormals)
            for (unsigned i = 0; i < src->mNumVertices; ++i) {
                Vec3 n(src->mNormals[i].x, src->mNormals[i].y, src->mNormals[i].z);
                float len = length(n);
                mesh.normals.push_back(len > 0 ? n / len : n);
            }
        if (src->mTextureCoords[0])
            for (unsigned i = 0; i < src->mNumVertices; ++i)
                mesh.uvs.emplace_back(src->mTextureCoords[0][i].x, src->mTextureCoords[0][i].y);
        for (unsigned f = 0; f < src->mNumFaces; ++f) {
            const aiFace& face = src->mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines survive triangulation
            bool ok = true;
            for (unsigned k = 0; k < 3; ++k) ok = ok && face.mIndices[k] < src->mNumVertices;
            if (!ok) throw Error(SourceLocation{path, 0, 0}, "mesh has a vertex index out of range");
            mesh.indices.insert(mesh.indices.end(), face.mIndices, face.mIndices + 3);
        }
        if (!mesh.indices.empty()) scene.meshes.push_back(std::move(mesh));
    }
    if (scene.meshes.empty()) throw Error(SourceLocation{path, 0, 0}, "mesh file has no triangles");

    Vec3 lo, hi;
    scene.bounds(lo, hi);
    scene.camera = frameBounds(lo, hi);

    ParamSet env;
    env.location = ctx.location;
    env.add(Param{"rgb", "L", {1.0, 1.0, 1.0}, {}, {}, ctx.location});
    if (auto light = makeLight("infinite", env, Transform(), ctx)) scene.lights.push_back(std::move(light));
    return scene;
}

}  // namespace viscache
