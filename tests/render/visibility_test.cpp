#include "viscache/render/visibility.h"

#include <gtest/gtest.h>

#include "viscache/accel/embree_scene.h"
#include "viscache/util/rng.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/default_scenes.h"

namespace viscache {
namespace {

// ExactVisibility traces a batch's shadow rays as streams of 256; each answer must be the one
// Embree gives for that ray alone, in the batch's order, across the chunks' seams and for
// rays without an end (distant lights).
TEST(ExactVisibility, ABatchOfShadowRaysAnswersAsEachRayAlone) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    PerspectiveCamera camera(scene.camera, 48, 48);
    std::vector<ShadowQuery> queries;
    Rng rng(11);
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            SurfaceHit hit;
            if (!accel.intersect(camera.generateRay(x + 0.5f, y + 0.5f), &hit)) continue;
            auto ls = scene.lights[0]->sampleLi(hit.p, rng.next2D());
            if (!ls || !(dot(ls->wi, hit.ng) > 0)) continue;
            // Every seventh towards a light at infinity in the same direction: blocked by the
            // box's ceiling where the finite sample is not.
            const float distance = queries.size() % 7 == 3 ? kInfinity : ls->distance;
            queries.push_back({hit.p, hit.ng, ls->wi, 1, distance, rng.independentFloat(), 0});
        }
    ASSERT_GT(queries.size(), 600u);  // more than two chunks, the last one partial
    const ExactVisibility exact(accel);
    std::vector<float> batch(queries.size());
    exact.lightVisibilities(queries.data(), queries.size(), batch.data());
    size_t blocked = 0, open = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
        const ShadowQuery& q = queries[i];
        const float alone = accel.occluded(accel.shadowRay(q.p, q.ng, q.wi, q.distance)) ? 0 : 1;
        ASSERT_EQ(batch[i], alone) << "query " << i;
        ASSERT_EQ(batch[i], exact.lightVisibility(q)) << "query " << i;
        (alone == 0 ? blocked : open)++;
    }
    EXPECT_GT(blocked, 50u);
    EXPECT_GT(open, 50u);
}

}  // namespace
}  // namespace viscache
