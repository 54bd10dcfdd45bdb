#pragma once
// The viewer's camera: flies (moves along its own axes, turns about the scene's up) and orbits
// about a point, starting from the scene's camera and keeping its handedness (pbrt scenes often
// mirror the camera transform), so the first view is the image `viscache render` makes.

#include "viscache/scene/camera_path.h"
#include "viscache/scene/scene.h"
#include "viscache/util/math.h"

namespace viscache::view {

class FlyCamera {
public:
    /// Starts at `start` (the scene's camera).
    explicit FlyCamera(const CameraDesc& start);

    /// Back to the starting camera.
    void reset();
    /// Moves by `delta` in camera space: x to the image's right, y up, z forward (world units).
    void move(Vec3 delta);
    /// Looks around: positive yaw turns the view to the right (about the starting camera's up,
    /// so the horizon stays level), positive pitch up.
    void turn(float yawDegrees, float pitchDegrees);
    /// Swings the camera about `pivot`, turning with it so that the pivot stays where it is in
    /// the image: positive degX moves the camera to its right, positive degY up.
    void orbit(Vec3 pivot, float degX, float degY);

    /// The camera as the renderer takes it.
    CameraDesc desc() const;
    /// The camera as a camera-path keyframe from `pass` on (scene/camera_path.h).
    CameraKeyframe keyframe(int pass) const;

    Vec3 eye() const { return m_eye; }
    Vec3 right() const { return m_right; }
    Vec3 up() const { return m_up; }
    Vec3 forward() const { return m_forward; }
    float fovDegrees() const { return m_fov; }

private:
    /// The starting up, signed so that a positive turn about it takes forward towards right
    /// (the camera may mirror).
    Vec3 signedYawAxis() const;
    /// Rotates the camera's axes (and, for an orbit, its position about `pivot`).
    void rotate(Vec3 axis, float degrees);

    CameraDesc m_start;
    Vec3 m_eye, m_right, m_up, m_forward;  // unit axes in the world; right is the image's right
    Vec3 m_yawAxis;                        // the starting camera's up
    bool m_mirrored;                       // camera x = -(up x forward), as the start had it
    float m_fov;
};

}  // namespace viscache::view
