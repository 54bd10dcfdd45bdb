// The reference path tracer against an independent renderer: Tungsten's converged image of
// the pbrt Cornell box (../shared/scenes/cornell-box).
#include <gtest/gtest.h>

#include "support/scenes.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/analysis/image_metrics.h"
#include "viscache/render/path_tracer.h"
#include "viscache/render/progressive.h"
#include "viscache/scene/scene_loader.h"

namespace viscache {
namespace {

TEST(CornellBoxSlow, MatchesTungstenReference) {
    VISCACHE_REQUIRE_SCENE(path, "cornell-box");
    auto reference = test::sharedScene("cornell-box", "TungstenRender.exr");
    ASSERT_TRUE(reference.has_value());
    Scene scene = loadScene(path);
    EmbreeScene accel(scene);
    const int size = 128;  // the 1024^2 reference is box-filtered down by 8
    PerspectiveCamera cam(scene.camera, size, size);
    PathTracerSettings s;
    s.maxDepth = scene.maxDepth;
    PathTracer pt(accel, cam, s);
    Film film(size, size);
    ProgressiveSettings ps;
    ps.maxPasses = 256;
    ps.showProgress = false;
    renderProgressive(pt, film, ps);

    ImageErrors e = compareImages(film.toImage(), loadImage(*reference, false), 1.0f);
    // At 256 spp the noise alone contributes a relMSE of a few 1e-3 here; a wrong light,
    // camera or BSDF gives 0.05 or more.
    EXPECT_LT(e.relMse, 0.02);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(e.meanImage[k], e.meanReference[k], 0.02 * e.meanReference[k]) << "channel " << k;
}

}  // namespace
}  // namespace viscache
