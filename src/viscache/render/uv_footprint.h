#pragma once
// Ray differentials at a camera ray's hit: how the surface's uv changes from one camera sample
// to the next, which sets how much of an image map a lookup averages (pbrt-v3's
// SurfaceInteraction::ComputeDifferentials, for a pinhole camera).

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/scene.h"
#include "viscache/scene/tex_coord.h"

namespace viscache {

/// The texture lookup point at `hit` of a camera ray from `origin`, whose neighbouring samples
/// (one sample spacing away in x and in y) leave `origin` along `dirDx` and `dirDy`. The
/// neighbours meet the hit's tangent plane; their offsets are written in the triangle's uv.
/// A zero footprint where that is undefined (grazing rays, degenerate uvs).
TexCoord uvFootprint(const Scene& scene, const SurfaceHit& hit, Vec3 origin, Vec3 dirDx,
                     Vec3 dirDy);

}  // namespace viscache
