#include "viscache/cache/refinement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "viscache/cache/neighbours.h"
#include "viscache/scene/default_scenes.h"

namespace viscache {
namespace {

/// The neighbour graph is valid: links point at live records other than the record itself,
/// without repeats, each with a positive weight; rho and gamma are in [0, 1].
void expectValidGraph(const VisibilityCache& cache) {
    for (uint32_t s : cache.liveSlots()) {
        const Record& r = cache.record(s);
        std::set<uint32_t> seen;
        for (uint32_t n : r.neighbours) {
            if (n == kInvalidId) continue;
            ASSERT_NE(n, s);
            ASSERT_TRUE(cache.alive(n)) << "record " << s << " links to a removed record";
            ASSERT_TRUE(seen.insert(n).second) << "record " << s << " links twice to " << n;
            ASSERT_GT(neighbourWeight(r.p, r.n, cache.record(n).p, cache.record(n).n, cache.scale()), 0.0f);
        }
        ASSERT_GE(r.rho, 0.0f);
        ASSERT_LE(r.rho, 1.0f);
        ASSERT_GE(r.gamma, 0.0f);
        ASSERT_LE(r.gamma, 1.0f);
    }
}

struct CornellCache {
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera{scene.camera, 64, 64};
};

TEST(Refinement, NeverExceedsCapacityOrTheMemoryBudgetAndKeepsTheGraphValid) {
    CornellCache c;
    const size_t budget = 120 * VisibilityCache::bytesPerRecord(32) + 1000;
    CacheConfig config;
    config.mapResolution = 32;
    config.capacity = VisibilityCache::capacityForBudget(budget, 32);
    ASSERT_EQ(config.capacity, 120u);
    VisibilityCache cache(config);
    EXPECT_LE(cache.bytes(), budget);
    CacheRefiner refiner(c.accel, cache, 3);
    refiner.build(c.camera, 80);  // below capacity: steps first add records
    EXPECT_EQ(cache.size(), 80u);
    expectValidGraph(cache);
    int placed = 0;
    for (int s = 0; s < 300; ++s) {
        if (s % 10 == 0) {
            cache.decayUtility(0.5f);
            gatherCameraUtility(c.accel, c.camera, cache, 512, 1, 3, uint64_t(s));
        }
        StepResult r = refiner.step();
        placed += r.placed;
        ASSERT_LE(cache.size(), cache.capacity());
        if (r.placed && s >= 40) {
            EXPECT_NE(r.removed, kInvalidId) << "a full cache must remove";
        }
        if (s % 50 == 0) expectValidGraph(cache);
    }
    EXPECT_EQ(cache.size(), cache.capacity());
    EXPECT_GT(placed, 250);
    updateImportance(cache);
    expectValidGraph(cache);
    EXPECT_LE(cache.bytes(), budget);
}

TEST(Refinement, StepRemovesTheLeastAndRefinesNearTheMostImportantRecord) {
    CornellCache c;
    CacheConfig config;
    config.mapResolution = 32;
    config.capacity = 100;
    VisibilityCache cache(config);
    CacheRefiner refiner(c.accel, cache, 5);
    refiner.build(c.camera);
    gatherCameraUtility(c.accel, c.camera, cache, 2000, 1, 3, 1);
    ImportanceSummary before = updateImportance(cache);
    Vec3 nearJ = cache.record(before.highest).p;
    float lowest = cache.record(before.lowest).gamma;
    for (uint32_t s : cache.liveSlots()) EXPECT_GE(cache.record(s).gamma, lowest);
    StepResult r = refiner.step();
    ASSERT_TRUE(r.placed);
    EXPECT_EQ(r.removed, before.lowest);
    // The new record lies within reach of j: 1.25 d_f of the disc, d_f at most doubled
    // a few times; the cache's scale bounds d_f from above by far in this box.
    EXPECT_LT(distance(cache.record(r.added).p, nearJ), 1.0f);
}

// Paper Figure 5: with a static camera, refinement equalises importance.
TEST(RefinementSlow, GammaVarianceFallsOnAStaticCamera) {
    CornellCache c;
    CacheConfig config;
    config.mapResolution = 32;
    config.capacity = 200;
    VisibilityCache cache(config);
    CacheRefiner refiner(c.accel, cache, 11);
    refiner.build(c.camera);
    auto window = [&](int steps, int offset) {
        double sum = 0;
        for (int s = 0; s < steps; ++s) {
            if ((s + offset) % 10 == 0) {
                cache.decayUtility(0.5f);
                gatherCameraUtility(c.accel, c.camera, cache, 1024, 1, 3, uint64_t(s + offset));
            }
            sum += refiner.step().importance.variance;
        }
        return sum / steps;
    };
    double early = window(100, 0);
    window(800, 100);
    double late = window(100, 900);
    EXPECT_LT(late, 0.8 * early) << "early " << early << " late " << late;
}

}  // namespace
}  // namespace viscache
