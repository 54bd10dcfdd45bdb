#include "viscache/scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace viscache {
namespace {

float angleBetween(Vec3 a, Vec3 b) { return std::acos(clamp(dot(a, b), -1.0f, 1.0f)); }
float degrees(float radians) { return radians * 180.0f / kPi; }

CameraDesc lookingDownMinusZ(float fov) {
    CameraDesc desc;
    desc.cameraToWorld = Transform::lookAt(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(0, 1, 0)).inverse();
    desc.fovDegrees = fov;
    return desc;
}

TEST(Camera, CentreRayLooksAtTheTarget) {
    PerspectiveCamera cam(lookingDownMinusZ(40), 200, 100);
    Ray r = cam.generateRay(100, 50);
    EXPECT_NEAR(r.dir.z, -1.0f, 1e-6f);
    EXPECT_NEAR(r.origin.z, 5.0f, 1e-6f);
}

TEST(Camera, FovSpansTheShorterAxisOfALandscapeImage) {
    PerspectiveCamera cam(lookingDownMinusZ(40), 200, 100);
    Ray centre = cam.generateRay(100, 50), top = cam.generateRay(100, 0);
    EXPECT_NEAR(degrees(angleBetween(centre.dir, top.dir)), 20.0f, 1e-3f);
    EXPECT_GT(top.dir.y, 0.0f);  // raster y = 0 is the top of the image
}

TEST(Camera, FovSpansTheShorterAxisOfAPortraitImage) {
    PerspectiveCamera cam(lookingDownMinusZ(40), 100, 200);
    Ray centre = cam.generateRay(50, 100), left = cam.generateRay(0, 100);
    EXPECT_NEAR(degrees(angleBetween(centre.dir, left.dir)), 20.0f, 1e-3f);
}

TEST(Camera, RasterXGrowsAlongUpCrossForward) {
    // pbrt's (left-handed) LookAt defines camera +x as up x forward; raster x follows it.
    PerspectiveCamera cam(lookingDownMinusZ(40), 100, 100);
    Vec3 right = normalize(cross(Vec3(0, 1, 0), Vec3(0, 0, -1)));
    EXPECT_GT(dot(cam.generateRay(100, 50).dir, right), 0.0f);
}

TEST(Camera, ProjectInvertsGenerateRay) {
    PerspectiveCamera cam(lookingDownMinusZ(55), 320, 180);
    for (float px : {3.0f, 160.0f, 301.5f})
        for (float py : {1.0f, 90.0f, 170.25f}) {
            Ray r = cam.generateRay(px, py);
            float qx, qy;
            ASSERT_TRUE(cam.project(r.origin + r.dir * 3.0f, &qx, &qy));
            EXPECT_NEAR(qx, px, 1e-3f);
            EXPECT_NEAR(qy, py, 1e-3f);
        }
}

}  // namespace
}  // namespace viscache
