#pragma once
// Small scenes built in code for integrator tests with analytic answers.

#include <utility>
#include <vector>

#include "viscache/scene/scene.h"

namespace viscache::test {

/// A closed cube [-1,1]^3 whose inside walls are all Lambertian with `albedo` and emit `Le`
/// (two-sided), with a camera at the centre. Every ray sees radiance
/// Le * sum_{k=0}^{D} albedo^k for max depth D (Le / (1 - albedo) without a limit).
Scene makeFurnaceBox(float albedo, float Le);

/// An axis-aligned box [lo, hi] as a closed triangle mesh (12 triangles), for scenes of boxes.
TriangleMesh makeBoxMesh(Vec3 lo, Vec3 hi);

/// A grey matte scene of the given boxes (for cache tests), with a camera at `eye` looking
/// at `target`, finalized. Box `emissive` (if in range) is a two-sided area light of
/// radiance 1.
Scene makeBoxScene(const std::vector<std::pair<Vec3, Vec3>>& boxes, Vec3 eye, Vec3 target,
                   int emissive = -1);

}  // namespace viscache::test
