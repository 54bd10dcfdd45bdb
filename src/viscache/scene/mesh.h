#pragma once
// Triangle meshes in world space: every shape of a scene ends up as one of these.

#include <cstdint>
#include <string>
#include <vector>

#include "viscache/util/math.h"

namespace viscache {

/// Index meaning "none" for material and light ids.
inline constexpr uint32_t kInvalidId = 0xffffffffu;

/// pbrt's parameterisation of a triangle without uvs: its corners at (0,0), (1,0), (1,1).
inline constexpr Vec2 kDefaultTriangleUvs[3] = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};

/// A triangle mesh with world-space vertices. Quads are split into triangles on load.
struct TriangleMesh {
    std::vector<Vec3> positions;       ///< world space
    std::vector<Vec3> normals;         ///< per-vertex shading normals (world, unit) or empty
    std::vector<Vec2> uvs;             ///< per-vertex texture coordinates or empty
    std::vector<uint32_t> indices;     ///< three per triangle, into positions
    uint32_t materialId = kInvalidId;  ///< index into Scene::materials
    uint32_t lightId = kInvalidId;     ///< index into Scene::lights when emissive
    Color emission;                    ///< area light radiance L (zero if not emissive)
    bool twoSidedEmission = false;     ///< pbrt "twosided": emits on both sides
    /// pbrt ReverseOrientation (or a handedness-swapping transform): the emitting side and
    /// the geometric normal point the other way.
    bool flipNormals = false;
    std::string name;  ///< where it came from ("file.pbrt:12" or a mesh path), for messages

    size_t triangleCount() const { return indices.size() / 3; }
    /// Corner k's uv of the triangle whose indices start at `idx` (the default without uvs).
    Vec2 cornerUv(const uint32_t* idx, int k) const {
        return uvs.empty() ? kDefaultTriangleUvs[k] : uvs[idx[k]];
    }
};

}  // namespace viscache
