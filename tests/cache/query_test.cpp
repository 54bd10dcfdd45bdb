#include "viscache/cache/query.h"

#include <gtest/gtest.h>

#include "support/cache_config.h"
#include "support/scene_factories.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/map_renderer.h"
#include "viscache/cache/record_grid.h"
#include "viscache/cache/refinement.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

TEST(CacheQuery, RecordSeesWhatAnExactRayFromItSees) {
    // A record on the floor under a small box: targets on the ceiling are hidden exactly
    // where the exact ray from the record's position is blocked.
    Scene scene = test::makeBoxScene({{Vec3(-5, -0.1f, -5), Vec3(5, 0, 5)},
                                      {Vec3(-5, 3, -5), Vec3(5, 3.1f, 5)},
                                      {Vec3(-0.5f, 1, -0.5f), Vec3(0.5f, 1.2f, 0.5f)}},
                                     Vec3(0, 1, 4), Vec3(0, 0, 0));
    EmbreeScene accel(scene);
    CacheConfig config;
    config.capacity = 1;
    config.mapResolution = 128;
    VisibilityCache cache(config);
    uint32_t r = cache.addRecord(Vec3(0, 0, 0), Vec3(0, 1, 0));
    MapRenderer(accel, cache).render(r);
    Rng rng(2);
    int agree = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 target(rng.nextFloat() * 8 - 4, 3.0f, rng.nextFloat() * 8 - 4);
        Vec3 origin(0, 0, 0);
        Vec3 d = target - origin;
        float len = length(d);
        bool exact = !accel.occluded(Ray{origin + Vec3(0, 1e-4f, 0), d / len, 0.0f, len * 0.999f});
        float sees = recordSees(cache, r, target, Vec3(0, -1, 0));
        ASSERT_GE(sees, 0.0f);
        agree += (sees >= 0.5f) == exact;
        ++n;
    }
    // Only targets whose ray passes within a texel of the box's silhouette may differ.
    EXPECT_GT(double(agree) / n, 0.98);
}

TEST(CacheQuery, DirectionsBelowTheRecordAreNotCaptured) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    CacheConfig config;
    config.capacity = 1;
    config.mapResolution = 32;
    VisibilityCache cache(config);
    uint32_t r = cache.addRecord(Vec3(0.3f, 0.0f, 0.3f), Vec3(0, 1, 0));
    MapRenderer(accel, cache).render(r);
    EXPECT_LT(recordSees(cache, r, Vec3(0.3f, -1.0f, 0.3f)), 0.0f);
    EXPECT_GE(recordSees(cache, r, Vec3(0.3f, 0.5f, 0.3f)), 0.0f);
}

/// The Cornell box with a built cache of 400 records (64 x 64 maps), seen at 64 x 64.
struct CornellCache {
    Scene scene = makeCornellBox();
    EmbreeScene accel{scene};
    PerspectiveCamera camera{scene.camera, 64, 64};
    VisibilityCache cache{test::cacheConfig(400, 64)};
    CornellCache() { CacheRefiner(accel, cache, 7).build(camera); }
};

TEST(CacheQuery, AgreesWithExactRaysBetweenSurfacePointsOfTheCornellBox) {
    CornellCache c;
    const EmbreeScene& accel = c.accel;
    const PerspectiveCamera& camera = c.camera;
    const VisibilityCache& cache = c.cache;
    Rng rng(8);
    int agree = 0, agreeBoth = 0, n = 0;
    while (n < 3000) {
        Ray ra = camera.generateRay(rng.nextFloat() * 64, rng.nextFloat() * 64);
        Ray rb = camera.generateRay(rng.nextFloat() * 64, rng.nextFloat() * 64);
        SurfaceHit a, b;
        if (!accel.intersect(ra, &a) || !accel.intersect(rb, &b)) continue;
        Vec3 na = faceForward(a.ng, -ra.dir), nb = faceForward(b.ng, -rb.dir);
        Vec3 ab = b.p - a.p;
        if (!(dot(na, ab) > 0 && dot(nb, -ab) > 0)) continue;
        Vec3 from = accel.offsetOrigin(a.p, na, ab), to = accel.offsetOrigin(b.p, nb, -ab);
        float len = distance(from, to);
        bool exact = !accel.occluded(Ray{from, (to - from) / len, 0.0f, len});
        CachedVisibility v = cachedVisibility(cache, b.p, nb, a.p, na);
        agree += ((v.visibility < 0 ? 1.0f : v.visibility) >= 0.5f) == exact;
        CachedVisibility both = cachedVisibilityBothEnds(cache, a.p, na, b.p, nb);
        agreeBoth += ((both.visibility < 0 ? 1.0f : both.visibility) >= 0.5f) == exact;
        // Visibility is symmetric, and so is the two-ended query.
        EXPECT_EQ(both.visibility, cachedVisibilityBothEnds(cache, b.p, nb, a.p, na).visibility);
        ++n;
    }
    EXPECT_GT(double(agree) / n, 0.9);
    EXPECT_GT(double(agreeBoth) / n, 0.9);
    EXPECT_GE(agreeBoth, agree - n / 100);  // averaging both ends does not lose accuracy
}

// Path tracing asks one record per light sample, picked by w (pickAnsweringRecord): over
// its random choice that answer must average to the w-weighted mean of the 3 records
// (answerVisibility), so the estimate is unbiased with respect to SPEC 7's query.
TEST(CacheQuery, OneRecordPickedByWeightAveragesToTheWeightedMean) {
    CornellCache c;
    const EmbreeScene& accel = c.accel;
    const PerspectiveCamera& camera = c.camera;
    const VisibilityCache& cache = c.cache;
    RecordGrid grid(cache);
    Rng rng(9);
    int compared = 0, partial = 0;
    while (compared < 300) {
        SurfaceHit a, b;
        if (!accel.intersect(camera.generateRay(rng.nextFloat() * 64, rng.nextFloat() * 64), &a) ||
            !accel.intersect(camera.generateRay(rng.nextFloat() * 64, rng.nextFloat() * 64), &b))
            continue;
        Vec3 na = faceForward(a.ng, camera.position() - a.p);
        VisibilityCandidates candidates = visibilityCandidates(cache, grid, a.p, na);
        CachedVisibility mean = answerVisibility(cache, candidates, b.p);
        if (mean.visibility < 0.0f) continue;
        // Stratified u: the average over the pick is exact up to the strata's width.
        constexpr int kStrata = 1000;
        double sum = 0.0;
        for (int k = 0; k < kStrata; ++k) {
            uint32_t slot = pickAnsweringRecord(cache, candidates, b.p, (k + 0.5f) / kStrata);
            ASSERT_NE(slot, kInvalidId);
            sum += recordSees(cache, slot, b.p);
        }
        EXPECT_NEAR(sum / kStrata, mean.visibility, 2e-3) << "pair " << compared;
        partial += mean.visibility > 0.01f && mean.visibility < 0.99f;
        ++compared;
    }
    EXPECT_GT(partial, 0);  // some pairs where the records disagree: the test has teeth
}

}  // namespace
}  // namespace viscache
