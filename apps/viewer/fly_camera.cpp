#include "fly_camera.h"

#include <cmath>

#include "viscache/util/transform.h"

namespace viscache::view {

namespace {

/// v rotated by `degrees` about the unit `axis` (Rodrigues).
Vec3 rotated(Vec3 v, Vec3 axis, float degrees) {
    const float a = degrees * kPi / 180.0f, c = std::cos(a), s = std::sin(a);
    return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1.0f - c));
}

}  // namespace

FlyCamera::FlyCamera(const CameraDesc& start) : m_start(start) { reset(); }

void FlyCamera::reset() {
    const Transform& t = m_start.cameraToWorld;
    m_eye = t.applyPoint(Vec3(0, 0, 0));
    // Camera space x is the image's right and y its up (camera.cpp), whatever the handedness.
    m_right = normalize(t.applyVector(Vec3(1, 0, 0)));
    m_up = normalize(t.applyVector(Vec3(0, 1, 0)));
    m_forward = normalize(t.applyVector(Vec3(0, 0, 1)));
    m_mirrored = dot(cross(m_up, m_forward), m_right) < 0.0f;
    m_yawAxis = m_up;
    m_fov = m_start.fovDegrees;
}

void FlyCamera::move(Vec3 delta) {
    m_eye = m_eye + m_right * delta.x + m_up * delta.y + m_forward * delta.z;
}

void FlyCamera::rotate(Vec3 axis, float degrees) {
    m_right = normalize(rotated(m_right, axis, degrees));
    m_up = normalize(rotated(m_up, axis, degrees));
    m_forward = normalize(rotated(m_forward, axis, degrees));
}

Vec3 FlyCamera::signedYawAxis() const {
    return dot(cross(m_yawAxis, m_forward), m_right) >= 0.0f ? m_yawAxis : -m_yawAxis;
}

void FlyCamera::turn(float yawDegrees, float pitchDegrees) {
    // About an axis a, a positive angle takes v towards a x v: the yaw axis is signed so that
    // forward goes towards right, the pitch axis so that it goes towards up.
    const Vec3 yawAxis = signedYawAxis();
    rotate(yawAxis, yawDegrees);
    // Past straight up or down the view would flip over: pitch stops short of it.
    const float elevation = std::asin(clamp(dot(m_forward, m_yawAxis), -1.0f, 1.0f)) * 180.0f / kPi;
    const float limit = 89.0f;
    const float pitch = clamp(elevation + pitchDegrees, -limit, limit) - elevation;
    rotate(normalize(cross(m_forward, m_up)), pitch);
}

void FlyCamera::orbit(Vec3 pivot, float degX, float degY) {
    // The camera moves right by degX: the offset from the pivot turns the way the view turns
    // when it looks left (yaw -degX), and the axes with it, so the pivot stays in the image.
    const Vec3 yawAxis = signedYawAxis();
    Vec3 offset = m_eye - pivot;
    offset = rotated(offset, yawAxis, -degX);
    rotate(yawAxis, -degX);
    const Vec3 pitchAxis = normalize(cross(m_forward, m_up));
    offset = rotated(offset, pitchAxis, -degY);
    rotate(pitchAxis, -degY);
    m_eye = pivot + offset;
}

CameraDesc FlyCamera::desc() const {
    Matrix4 m = Matrix4::identity();
    const Vec3 axes[4] = {m_right, m_up, m_forward, m_eye};
    for (int c = 0; c < 4; ++c) {
        m.m[0][c] = axes[c].x;
        m.m[1][c] = axes[c].y;
        m.m[2][c] = axes[c].z;
    }
    CameraDesc d;
    d.cameraToWorld = Transform(m);
    d.fovDegrees = m_fov;
    return d;
}

CameraKeyframe FlyCamera::keyframe(int pass) const {
    CameraKeyframe k;
    k.pass = pass;
    k.eye = m_eye;
    k.target = m_eye + m_forward;
    k.up = m_up;
    k.fovDegrees = m_fov;
    k.mirrored = m_mirrored;
    return k;
}

}  // namespace viscache::view
