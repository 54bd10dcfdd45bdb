#pragma once
// Ray differentials at a camera ray's hit: how the surface's uv changes from one camera sample
// to the next, which sets how much of an image map a lookup averages (pbrt-v3's
// SurfaceInteraction::ComputeDifferentials, for a pinhole camera).

#include "viscache/accel/embree_scene.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/material.h"
#include "viscache/scene/scene.h"
#include "viscache/scene/tex_coord.h"

namespace viscache {

/// The texture lookup point at `hit` of a camera ray from `origin`, whose neighbouring samples
/// (one sample spacing away in x and in y) leave `origin` along `dirDx` and `dirDy`. The
/// neighbours meet the hit's tangent plane; their offsets are written in the triangle's uv.
/// A zero footprint where that is undefined (grazing rays, degenerate uvs).
TexCoord uvFootprint(const Scene& scene, const SurfaceHit& hit, Vec3 origin, Vec3 dirDx,
                     Vec3 dirDy);

/// Where `hit`'s textures are looked up, for a path from `camera` whose samples are `spacing`
/// pixels apart (PathTracerSettings::sampleSpacing; 0: no differentials):
/// - a material that filters no image, or spacing 0: the uv alone;
/// - the camera ray's own hit (`cameraRaster`: the sample it went through): its ray
///   differentials, from the neighbouring samples one spacing away in x and in y;
/// - a later hit with a triangle (cameraRaster null): pbrt-v4's approximation from the camera;
/// - a cached vertex (no triangle): the uv alone, the textures' finest level.
TexCoord textureLookupPoint(const Scene& scene, const PerspectiveCamera& camera, float spacing,
                            const SurfaceHit& hit, const Material& material,
                            const Vec2* cameraRaster);

}  // namespace viscache
