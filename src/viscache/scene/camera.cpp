#include "viscache/scene/camera.h"

#include <algorithm>
#include <cmath>

namespace viscache {

PerspectiveCamera::PerspectiveCamera(const CameraDesc& desc, int width, int height)
    : m_cameraToWorld(desc.cameraToWorld), m_width(width), m_height(height) {
    // pbrt: the screen window is [-aspect, aspect] x [-1, 1] for landscape images and
    // [-1, 1] x [-1/aspect, 1/aspect] for portrait ones, so fov applies to the shorter axis.
    float aspect = float(width) / float(height);
    float tanHalf = std::tan(0.5f * desc.fovDegrees * kPi / 180.0f);
    m_screenX = (aspect >= 1.0f ? aspect : 1.0f) * tanHalf;
    m_screenY = (aspect >= 1.0f ? 1.0f : 1.0f / aspect) * tanHalf;
    m_position = m_cameraToWorld.applyPoint(Vec3(0, 0, 0));
    m_right = m_cameraToWorld.applyVector(Vec3(1, 0, 0));
    m_up = m_cameraToWorld.applyVector(Vec3(0, 1, 0));
}

Ray PerspectiveCamera::generateRay(float px, float py) const {
    float sx = (2.0f * px / float(m_width) - 1.0f) * m_screenX;
    float sy = (1.0f - 2.0f * py / float(m_height)) * m_screenY;
    Ray ray;
    ray.origin = m_position;
    ray.dir = normalize(m_cameraToWorld.applyVector(Vec3(sx, sy, 1.0f)));
    return ray;
}

void PerspectiveCamera::approximateNeighbours(Vec3 p, float spacing, Vec3 dirs[2]) const {
    const Vec3 d = normalize(p - m_position);
    Vec3 across = m_right - d * dot(m_right, d);
    if (!(lengthSquared(across) > 1e-8f)) across = m_up - d * dot(m_up, d);
    const Vec3 u = normalize(across), v = cross(d, u);
    // One pixel spans 2 screenX / width at z = 1, the centre of the image.
    const float step = std::max(spacing, 0.125f) * 2.0f * m_screenX / float(m_width);
    dirs[0] = normalize(d + u * step);
    dirs[1] = normalize(d + v * step);
}

bool PerspectiveCamera::project(Vec3 world, float* px, float* py) const {
    Transform worldToCamera = m_cameraToWorld.inverse();
    Vec3 c = worldToCamera.applyPoint(world);
    if (c.z <= 0) return false;
    float sx = c.x / c.z / m_screenX, sy = c.y / c.z / m_screenY;
    *px = (sx + 1.0f) * 0.5f * float(m_width);
    *py = (1.0f - sy) * 0.5f * float(m_height);
    return true;
}

}  // namespace viscache
