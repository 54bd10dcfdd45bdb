#include "fly_camera.h"

#include <gtest/gtest.h>

#include "viscache/scene/camera.h"
#include "viscache/scene/default_scenes.h"

namespace viscache::view {
namespace {

constexpr int kW = 200, kH = 100;

Vec2 projected(const FlyCamera& camera, Vec3 p) {
    PerspectiveCamera c(camera.desc(), kW, kH);
    Vec2 r(-1, -1);
    EXPECT_TRUE(c.project(p, &r.x, &r.y));
    return r;
}

/// The Cornell box's camera mirrors (det < 0, as most exported pbrt scenes); a LookAt camera
/// does not. The viewer must act alike on both.
std::vector<CameraDesc> startingCameras() {
    CameraKeyframe k;
    k.eye = Vec3(1, 2, 3);
    k.target = Vec3(0, 1, 0);
    k.fovDegrees = 40;
    return {makeCornellBox().camera, k.camera()};
}

TEST(FlyCamera, StartsAsTheSceneCameraAndResetsToIt) {
    for (const CameraDesc& start : startingCameras()) {
        FlyCamera camera(start);
        camera.move(Vec3(0.3f, -0.2f, 0.5f));
        camera.turn(20, 10);
        camera.reset();
        PerspectiveCamera a(start, kW, kH), b(camera.desc(), kW, kH);
        for (Vec2 p : {Vec2(10, 10), Vec2(150, 80)}) {
            Ray ra = a.generateRay(p.x, p.y), rb = b.generateRay(p.x, p.y);
            EXPECT_LT(length(ra.origin - rb.origin), 1e-5f);
            EXPECT_LT(length(ra.dir - rb.dir), 1e-5f);
        }
    }
}

TEST(FlyCamera, MovingRightShiftsTheImageLeftAndTurningRightToo) {
    for (const CameraDesc& start : startingCameras()) {
        FlyCamera camera(start);
        const Vec3 ahead = camera.eye() + camera.forward() * 2.0f;
        EXPECT_NEAR(projected(camera, ahead).x, kW / 2, 1e-3f);
        FlyCamera moved = camera;
        moved.move(Vec3(0.1f, 0, 0));
        EXPECT_LT(projected(moved, ahead).x, kW / 2 - 1);
        FlyCamera raised = camera;
        raised.move(Vec3(0, 0.1f, 0));
        EXPECT_GT(projected(raised, ahead).y,
                  kH / 2 + 1);  // lower in the image: raster y grows down
        FlyCamera turned = camera;
        turned.turn(5, 0);
        EXPECT_LT(projected(turned, ahead).x, kW / 2 - 1);
        FlyCamera pitched = camera;
        pitched.turn(0, 5);
        EXPECT_GT(projected(pitched, ahead).y, kH / 2 + 1);
    }
}

TEST(FlyCamera, OrbitKeepsThePivotInPlaceAndItsDistance) {
    for (const CameraDesc& start : startingCameras()) {
        FlyCamera camera(start);
        const Vec3 pivot = camera.eye() + camera.forward() * 2.0f + camera.right() * 0.3f;
        const Vec2 before = projected(camera, pivot);
        const float distance = length(pivot - camera.eye());
        const Vec3 eyeBefore = camera.eye();
        camera.orbit(pivot, 25, 10);
        const Vec2 after = projected(camera, pivot);
        EXPECT_NEAR(after.x, before.x, 0.05f);
        EXPECT_NEAR(after.y, before.y, 0.05f);
        EXPECT_NEAR(length(pivot - camera.eye()), distance, 1e-4f);
        // Positive degX moved the camera to its right.
        FlyCamera start2(start);
        EXPECT_GT(dot(camera.eye() - eyeBefore, start2.right()), 0.1f);
    }
}

TEST(FlyCamera, PitchStopsShortOfStraightUp) {
    FlyCamera camera(startingCameras()[0]);
    camera.turn(0, 200);
    EXPECT_LT(dot(camera.forward(), FlyCamera(startingCameras()[0]).up()), 1.0f);
    EXPECT_GT(length(cross(camera.forward(), camera.up())), 0.99f);
}

TEST(FlyCamera, KeyframeGivesTheSameCameraMirroredOrNot) {
    for (const CameraDesc& start : startingCameras()) {
        FlyCamera camera(start);
        camera.move(Vec3(0.2f, 0.1f, -0.3f));
        camera.turn(-15, 7);
        const CameraKeyframe k = camera.keyframe(64);
        EXPECT_EQ(k.pass, 64);
        PerspectiveCamera a(camera.desc(), kW, kH), b(k.camera(), kW, kH);
        for (Vec2 p : {Vec2(0, 0), Vec2(170, 30), Vec2(100, 50)}) {
            Ray ra = a.generateRay(p.x, p.y), rb = b.generateRay(p.x, p.y);
            EXPECT_LT(length(ra.origin - rb.origin), 1e-4f);
            EXPECT_LT(length(ra.dir - rb.dir), 1e-4f) << "mirrored " << k.mirrored;
        }
    }
    EXPECT_TRUE(FlyCamera(startingCameras()[0]).keyframe(0).mirrored);
    EXPECT_FALSE(FlyCamera(startingCameras()[1]).keyframe(0).mirrored);
}

}  // namespace
}  // namespace viscache::view
