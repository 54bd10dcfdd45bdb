// Filtered image textures in a render: the camera's ray differentials select how much of a
// texture each lookup averages, which must change noise, not the converged image.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/film_helpers.h"
#include "support/temp_files.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/render/path_tracer.h"
#include "viscache/scene/scene_loader.h"

namespace viscache {
namespace {

/// A plane under a white sky, seen at a slant so that far away many texels fall in a pixel,
/// textured with a fine texel checker.
Scene texturedPlane(const std::filesystem::path& dir) {
    test::writeRgbImage((dir / "checker.exr").string(), test::makeImage(512, 512, [](int x, int y) {
                            return Color(float((x + y) & 1));
                        }));
    const std::string text = R"(
LookAt 0 1 -1  0 0 3  0 1 0
Camera "perspective" "float fov" 60
Film "image" "integer xresolution" 32 "integer yresolution" 32
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
Texture "checks" "spectrum" "imagemap" "string filename" "checker.exr" "float uscale" 4 "float vscale" 4
Material "matte" "texture Kd" "checks"
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3]
  "point P" [-8 0 -1  8 0 -1  8 0 15  -8 0 15] "float uv" [0 0 1 0 1 1 0 1]
WorldEnd
)";
    return loadPbrtString(text, "plane.pbrt", dir.string());
}

TEST(TextureFiltering, ATexturedPlaneConvergesToTheSameImageFilteredOrNot) {
    const auto dir = test::freshTempDirForCurrentTest();
    const Scene scene = texturedPlane(dir);
    EmbreeScene accel(scene);
    PerspectiveCamera camera(scene.camera, 32, 32);
    const int spp = 256;
    auto render = [&](float spacing, uint64_t seed) {
        PathTracerSettings s;
        s.maxDepth = 1;
        s.sampleSpacing = spacing;
        PathTracer pt(accel, camera, s);
        return test::renderPasses(pt, 32, 32, spp, seed);
    };
    // A pixel-wide footprint (spacing 1) blurs the texture over each pixel, as the pixel's own
    // samples average it: the same image, within the noise that two seeds give (each render
    // with a seed of its own, so that shared random numbers cannot hide a difference).
    const Film plain = render(0.0f, 1), plainAgain = render(0.0f, 2);
    const Film filtered = render(1.0f, 3), filteredAgain = render(1.0f, 4);
    const double noise = test::rmseBetween(plain, plainAgain);
    EXPECT_LT(test::rmseBetween(plain, filtered), noise);
    const Color a = test::meanOf(plain), b = test::meanOf(filtered);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 0.01 * a[k]);
    // And filtering removes much of the texture's noise: its pixels vary less between seeds.
    EXPECT_LT(test::rmseBetween(filtered, filteredAgain), 0.7 * noise);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace viscache
