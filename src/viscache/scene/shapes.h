#pragma once
// Turning pbrt Shape directives into object-space triangle meshes, and moving them to world
// space. The builder decides which shapes to make; this file knows their geometry.

#include "viscache/scene/mesh.h"
#include "viscache/scene/params.h"
#include "viscache/scene/ply.h"
#include "viscache/util/transform.h"

namespace viscache {

/// Shape "trianglemesh": "integer indices", "point P", optional "normal N" and "float uv"
/// (or "st", or "point2 uv"). Throws Error at the offending parameter when indices are not
/// triples or out of range, P is empty, or N/uv counts differ from P's.
TriangleMesh makeTriangleMesh(const ParamSet& params);

/// A PLY mesh as a TriangleMesh (object space).
TriangleMesh fromPly(PlyMesh&& ply);

/// Shape "sphere" of `radius` at the origin as `nPhi` x `nTheta` quads, with analytic normals
/// and pbrt's uv (u = phi / 2pi, v from z = -r to z = +r); triangles wind counter-clockwise
/// seen from outside.
TriangleMesh tessellateSphere(float radius, int nPhi = 64, int nTheta = 32);

/// Moves `mesh` to world space: points by `toWorld`, normals by its inverse transpose
/// (renormalised).
void transformMesh(TriangleMesh& mesh, const Transform& toWorld);

}  // namespace viscache
