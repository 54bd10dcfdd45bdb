#include "viscache/scene/camera_path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "viscache/scene/camera.h"
#include "viscache/util/error.h"

namespace viscache {
namespace {

using testing::HasSubstr;

TEST(CameraPath, ParsesKeyframesAndPicksTheOneInEffect) {
    auto path = parseCameraPath("# comment\n0  0 1 5  0 1 0  0 1 0  40\n\n16 1 1 5 0 1 0 0 1 0 30 # turn\n",
                                "path.txt");
    ASSERT_EQ(path.size(), 2u);
    EXPECT_EQ(path[1].pass, 16);
    EXPECT_EQ(path[1].fovDegrees, 30.0f);
    EXPECT_EQ(keyframeAt(path, 0), 0);
    EXPECT_EQ(keyframeAt(path, 15), 0);
    EXPECT_EQ(keyframeAt(path, 16), 1);
    // The keyframe's camera sits at the eye and looks at the target.
    PerspectiveCamera cam(path[0].camera(), 10, 10);
    Ray r = cam.generateRay(5, 5);
    EXPECT_NEAR(r.origin.z, 5.0f, 1e-5f);
    EXPECT_NEAR(r.dir.z, -1.0f, 1e-5f);
}

TEST(CameraPath, MirroredFlipsTheImagesXAxisAsPbrtsScale) {
    auto path = parseCameraPath("0 0 1 5 0 1 0 0 1 0 40\n1 0 1 5 0 1 0 0 1 0 40 mirrored\n", "p.txt");
    ASSERT_EQ(path.size(), 2u);
    EXPECT_FALSE(path[0].mirrored);
    EXPECT_TRUE(path[1].mirrored);
    EXPECT_FALSE(path[0].camera().cameraToWorld.swapsHandedness());
    EXPECT_TRUE(path[1].camera().cameraToWorld.swapsHandedness());
    // The same view, left and right swapped.
    PerspectiveCamera plain(path[0].camera(), 10, 10), mirrored(path[1].camera(), 10, 10);
    const Ray a = plain.generateRay(1, 4), b = mirrored.generateRay(9, 4);
    EXPECT_LT(length(a.dir - b.dir), 1e-5f);
}

TEST(CameraPath, MalformedLinesNameTheFileAndLine) {
    auto message = [](const std::string& text) {
        try {
            parseCameraPath(text, "cam.txt");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_THAT(message("0 0 1 5 0 1 0 0 1 0\n"), HasSubstr("cam.txt:1: expected PASS"));
    EXPECT_THAT(message("0 0 1 5 0 1 0 0 1 0 40 7\n"), HasSubstr("cam.txt:1: unexpected '7'"));
    EXPECT_THAT(message("0 0 1 5 0 1 0 0 1 0 40 mirrored x\n"), HasSubstr("cam.txt:1: unexpected 'x' after 'mirrored'"));
    EXPECT_THAT(message("4 0 1 5 0 1 0 0 1 0 40\n2 0 1 5 0 1 0 0 1 0 40\n"),
                HasSubstr("cam.txt:2: keyframes must be in increasing pass order"));
    EXPECT_THAT(message("0 0 1 5 0 1 5 0 1 0 40\n"), HasSubstr("cam.txt:1: eye and look-at coincide"));
    EXPECT_THAT(message("0 0 1 5 0 1 0 0 1 0 200\n"), HasSubstr("field of view"));
    EXPECT_THAT(message("# nothing\n"), HasSubstr("no keyframes"));
}

}  // namespace
}  // namespace viscache
