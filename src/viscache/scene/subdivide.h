#pragma once
// Splitting every triangle of a scene into 4^K by its edge midpoints (`--subdivide K`): the
// surfaces, their shading normals and uvs stay what they were, while the triangle count, the
// BVH and the shadow maps' cost grow. It is how the paper's regime of millions of triangles
// is reached from our scenes (issue 16: the cache's cost should not grow with the scene).

#include <cstdint>

#include "viscache/scene/scene.h"

namespace viscache {

/// Triangles of `scene` after `levels` subdivisions (4^levels per triangle).
uint64_t subdividedTriangles(const Scene& scene, int levels);

/// Bytes that `levels` subdivisions ask for while the scene and its BVH are built: the
/// subdivided meshes (indices, positions, normals, uvs) and Embree's BVH over them.
double subdivisionBytes(const Scene& scene, int levels);

/// Splits each triangle of every mesh into four by its edge midpoints, `levels` times.
/// Midpoints are shared between the triangles of an edge (the mesh stays watertight where it
/// was). Positions and uvs are the edges' midpoints; normals are the unnormalised mean of the
/// edge's two, so that interpolating them across a new triangle gives, once normalised, the
/// shading normal the original triangle gave at that point. Winding is kept. Emissive meshes'
/// area lights are rebuilt over their new triangles (the same area and power).
/// Throws Error, before allocating, when the result would exceed 2^32 - 1 vertices or
/// triangles of a mesh, or this machine's memory (subdivisionBytes).
void subdivideScene(Scene& scene, int levels);

}  // namespace viscache
