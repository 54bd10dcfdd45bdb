#pragma once
// Pinhole perspective camera with pbrt's conventions.

#include "viscache/scene/scene.h"
#include "viscache/util/math.h"

namespace viscache {

/// A ray: origin, unit direction and the valid parametric interval.
struct Ray {
    Vec3 origin;
    Vec3 dir;
    float tMin = 0.0f;
    float tMax = kInfinity;
};

/// pbrt-v3 "perspective" camera: the field of view spans the shorter image axis, raster y
/// grows downwards, camera space is left-handed with +z forward.
class PerspectiveCamera {
public:
    /// Camera for an image of `width` x `height` pixels (the film may be resized: the field of
    /// view of the shorter axis stays the same, as in pbrt).
    PerspectiveCamera(const CameraDesc& desc, int width, int height);

    /// Primary ray through continuous raster position (px, py) in [0, width] x [0, height].
    Ray generateRay(float px, float py) const;

    /// Approximate ray differentials for a point `p` that no camera ray reached directly (a
    /// later bounce), after pbrt-v4: the directions of two rays from the camera that pass
    /// `spacing` pixels' angle (at least 1/8, pbrt-v4's floor) beside the ray towards p, in
    /// two directions across it, into dirs[0] and dirs[1]. The angle is the image centre's
    /// (pbrt-v4 takes the smallest over the image, which is a little less).
    void approximateNeighbours(Vec3 p, float spacing, Vec3 dirs[2]) const;

    /// Raster position of a world-space point, false if it is behind the camera.
    bool project(Vec3 world, float* px, float* py) const;

    int width() const { return m_width; }
    int height() const { return m_height; }
    Vec3 position() const { return m_position; }

private:
    Transform m_cameraToWorld;
    int m_width, m_height;
    float m_screenX, m_screenY;  // half extents of the screen window at z = 1
    Vec3 m_position;
    Vec3 m_right, m_up;  // the camera's x and y axes in the world, for approximateNeighbours
};

}  // namespace viscache
