#include "viscache/cache/correlation.h"

#include <gtest/gtest.h>

#include "support/cache_config.h"
#include "support/cornell_cache.h"
#include "support/scene_factories.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/map_renderer.h"
#include "viscache/cache/neighbours.h"

namespace viscache {
namespace {

// Two records whose maps are rendered against `scene`; returns their mutual agreement.
struct TwoRecords {
    Scene scene;
    EmbreeScene accel;
    VisibilityCache cache;
    CorrelationEstimator estimator;
    uint32_t a, b;

    TwoRecords(Scene s, Vec3 pa, Vec3 pb, Vec3 n)
        : scene(std::move(s)),
          accel(scene),
          cache(test::cacheConfig(2, 64)),
          estimator(cache.layout()) {
        a = cache.addRecord(pa, n);
        b = cache.addRecord(pb, n);
        MapRenderer renderer(accel, cache);
        renderer.render(a);
        renderer.render(b);
        cache.setScale(1.0f);
        linkNeighbours(cache, a);
        linkNeighbours(cache, b);
    }
};

TEST(Correlation, RecordsOnAnOpenPlaneUnderACeilingCorrelateFully) {
    // A floor and, 2 m above it, a ceiling much wider than the records' separation: both
    // records see the same ceiling points (and the same sky past its edges).
    Scene scene = test::makeBoxScene(
        {{Vec3(-50, -0.1f, -50), Vec3(50, 0, 50)}, {Vec3(-50, 2, -50), Vec3(50, 2.1f, 50)}},
        Vec3(0, 1, 5), Vec3(0, 0, 0));
    TwoRecords t(std::move(scene), Vec3(0, 0, 0), Vec3(0.1f, 0, 0), Vec3(0, 1, 0));
    EXPECT_EQ(t.cache.record(t.a).neighbours[0], t.b);
    EXPECT_GT(t.estimator.agreement(t.cache, t.a, t.b), 0.97f);
    EXPECT_GT(t.estimator.correlation(t.cache, t.a), 0.97f);
}

TEST(Correlation, RecordsOnTheTwoSidesOfAThinWallDoNot) {
    // A closed room split by a 1 cm wall from floor to ceiling; the records stand 5 cm to
    // either side of it. Everything one of them sees lies in its own half of the room.
    Scene scene = test::makeBoxScene({{Vec3(-3, -0.1f, -3), Vec3(3, 0, 3)},  // floor
                                      {Vec3(-3, 2, -3), Vec3(3, 2.1f, 3)},   // ceiling
                                      {Vec3(-3.1f, 0, -3), Vec3(-3, 2, 3)},  // walls
                                      {Vec3(3, 0, -3), Vec3(3.1f, 2, 3)},
                                      {Vec3(-3, 0, -3.1f), Vec3(3, 2, -3)},
                                      {Vec3(-3, 0, 3), Vec3(3, 2, 3.1f)},
                                      {Vec3(-0.005f, 0, -3), Vec3(0.005f, 2, 3)}},  // thin wall
                                     Vec3(-1, 1, 2), Vec3(-1, 0, 0));
    TwoRecords t(std::move(scene), Vec3(-0.05f, 0, 0), Vec3(0.05f, 0, 0), Vec3(0, 1, 0));
    // The points each one sees on the wall lie within tau of those the other sees on the
    // wall's other face, but they are different surfaces; a few percent slack for texels
    // straddling the wall's foot.
    EXPECT_LT(t.estimator.agreement(t.cache, t.a, t.b), 0.05f);
    EXPECT_LT(t.estimator.agreement(t.cache, t.b, t.a), 0.05f);
}

// correlation() counts in vector lanes what agreement() counts one direction at a time: the
// same operations in the same order, so the same count for every record and neighbour, at
// map resolutions whose disc rows end anywhere in a vector.
TEST(Correlation, LanesCountAsTheReferenceDoes) {
    for (int resolution : {64, 37}) {
        test::CornellBoxCache c(32, 300, resolution, 5);
        CorrelationEstimator estimator(c.cache.layout());
        int pairs = 0;
        for (uint32_t s : c.cache.liveSlots()) {
            float sum = 0.0f;
            int count = 0;
            for (uint32_t n : c.cache.record(s).neighbours) {
                if (n == kInvalidId || !c.cache.alive(n)) continue;
                sum += estimator.agreement(c.cache, s, n);
                ++count;
            }
            pairs += count;
            const float expected = count ? sum / float(count) : 0.0f;
            ASSERT_EQ(estimator.correlation(c.cache, s), expected)
                << "record " << s << " at resolution " << resolution;
        }
        EXPECT_GT(pairs, 600);
    }
}

TEST(Correlation, DirectionsAreStratifiedOverTheHemisphere) {
    VisibilityCache cache(test::cacheConfig(2, 64));
    CorrelationEstimator e(cache.layout(), 1024);
    EXPECT_EQ(e.directionCount(), 1024u);
}

}  // namespace
}  // namespace viscache
