#include "viscache/cache/query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "support/cache_config.h"
#include "support/cornell_cache.h"
#include "support/scene_factories.h"
#include "support/sheet_over_floor.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/map_renderer.h"
#include "viscache/cache/neighbours.h"
#include "viscache/cache/paraboloid.h"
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

TEST(CacheQuery, AGrazingTexelCountsNoNearerThanTheLargestSlopeAllows) {
    // The map at the origin looks along z; its centre texel's ray meets a steep plane through
    // a target 10 away at half the target's distance. A stored distance between that meet
    // and ReceiverPlane::nearest (the slope-scaled bias at kMaxSlope) does not see the
    // target, whatever the plane says; one at `nearest` does.
    const int R = 128;
    const Vec2 c = paraboloid::texelCentre(R / 2, R / 2, R);
    const Vec3 d = paraboloid::toDirection(c);
    const float alpha = 0.05f, dist = 10.0f;
    const Vec3 target = dist * Vec3(std::sin(alpha), 0.0f, std::cos(alpha));
    // n = (-1, 0, k) normalised with n . (s d - target) = 0 at s = dist / 2.
    const float s = 0.5f * dist;
    const Vec3 n = normalize(Vec3(-1.0f, 0.0f, (target.x - s * d.x) / (target.z - s * d.z)));
    const float meet = dot(n, target) / dot(n, d);  // where the texel's ray meets the plane
    ASSERT_NEAR(meet, s, 0.01f * dist);
    const detail::ReceiverPlane plane{n, dot(target, n), dist,
                                      detail::nearestPlaneReach(dist, normalize(target).z, R), R};
    ASSERT_LT(meet, 0.95f * plane.nearest);
    auto sees = [&](float stored) { return plane(R / 2, R / 2, Imath::half(stored).bits()); };
    EXPECT_FALSE(sees(0.5f * (meet + plane.nearest)));
    EXPECT_TRUE(sees(plane.nearest * 1.002f));
    EXPECT_TRUE(sees(dist));
}

TEST(CacheQuery, ASheetJustAboveAGrazingReceiverHidesIt) {
    // test::SheetOverFloor: a floor point under the sheet at horizontal distance L is seen
    // at tan(theta) = L from the floor's normal, and its ray meets the sheet at 95% of its
    // distance: within a slope-scaled bias (tan(theta) texel widths, 8-12% of the distance
    // at R = 128 for L = 2.5-3.7, which saw such points 94%, and 86% for L = 5-9), but in
    // front of the floor's plane by more than kDepthBias along the texels nearer than the
    // point. The texels beyond it are held to the point's own distance, which the sheet lies
    // beyond (a receiver's plane may end at the point: a table's edge), so they still see
    // it: up to half of the filter's weight at these angles.
    const test::SheetOverFloor sheet;
    const EmbreeScene& accel = sheet.accel;
    const VisibilityCache& cache = sheet.cache;
    const Vec3 origin = sheet.origin, up(0, 1, 0);
    const uint32_t r = sheet.record;
    const Record& record = cache.record(r);
    Rng rng(5);
    // The mean answer, scalar and in lanes, for floor points with zNear < z < zFar, under
    // the sheet or beside it, farther from the sheet's edges than the 2x2 texels reach.
    auto meanSees = [&](bool under, float zNear, float zFar, double* scalar, double* batch) {
        float x[kMaxBatch], y[kMaxBatch], z[kMaxBatch], nx[kMaxBatch], ny[kMaxBatch], nz[kMaxBatch];
        *scalar = 0.0;
        for (int k = 0; k < kMaxBatch; ++k) {
            Vec3 target(rng.nextFloat() * 1.2f - 0.6f + (under ? 0.0f : 4.0f), 0.0f,
                        zNear + (zFar - zNear) * rng.nextFloat());
            Vec3 d = target - origin;
            const float len = length(d);
            ASSERT_EQ(accel.occluded(Ray{origin, d / len, 0.0f, len * 0.999f}), under);
            *scalar += recordSees(cache, r, target, up);
            x[k] = target.x, y[k] = target.y, z[k] = target.z, nx[k] = 0, ny[k] = 1, nz[k] = 0;
        }
        float out[kMaxBatch];
        mapSeesBatch(cache.layout(), cache.distanceMap(r), record.p, record.frame,
                     TargetBatch{x, y, z, nx, ny, nz, kMaxBatch}, out);
        *batch = 0.0;
        for (float v : out) *batch += v;
        *scalar /= kMaxBatch, *batch /= kMaxBatch;
    };
    double scalar, batch;
    {
        SCOPED_TRACE("under the sheet, tan(theta) 2.5-3.7");
        meanSees(true, 2.5f, 3.7f, &scalar, &batch);
        EXPECT_LT(scalar, 0.5);
        EXPECT_LT(batch, 0.5);
    }
    {
        // The floor, grazing as it is, does not shadow itself.
        SCOPED_TRACE("beside it, in the open, tan(theta) 2.5-3.7");
        meanSees(false, 2.5f, 3.7f, &scalar, &batch);
        EXPECT_GT(scalar, 0.95);
        EXPECT_GT(batch, 0.95);
    }
    {
        // Past kMaxSlope a texel's plane distance counts no nearer than the largest
        // slope-scaled bias allows: the sheet still hides the floor, and the open floor
        // there shadows itself as much as with that bias (92%, where it saw itself over
        // 95% without the limit).
        SCOPED_TRACE("under the sheet, tan(theta) 5-9");
        meanSees(true, 5.0f, 9.0f, &scalar, &batch);
        EXPECT_LT(scalar, 0.5);
        EXPECT_LT(batch, 0.5);
    }
}

TEST(CacheQuery, AWindowFrameJustInFrontOfALightBlocksItByItsMesh) {
    // A record on the floor, a light slab 3 m above it and a frame 1-3 cm below the light
    // over its half x < 0: closer to the light than any depth tolerance tells apart (1% of
    // the distance and more towards the rim), but another mesh (SPEC 7).
    Scene scene = test::makeBoxScene({{Vec3(-5, -0.1f, -5), Vec3(5, 0, 5)},
                                      {Vec3(-1, 3.0f, -1), Vec3(1, 3.02f, 1)},
                                      {Vec3(-1.2f, 2.97f, -1.2f), Vec3(0, 2.99f, 1.2f)}},
                                     Vec3(0, 1, 4), Vec3(0, 0, 0), /*emissive=*/1);
    ASSERT_EQ(scene.meshes[1].lightId, 0u);
    EmbreeScene accel(scene);
    CacheConfig config;
    config.capacity = 1;
    VisibilityCache cache(config);
    const Vec3 origin(0.3f, 0, 0.2f);
    uint32_t r = cache.addRecord(origin, Vec3(0, 1, 0));
    MapRenderer(accel, cache).render(r);
    Rng rng(3);
    int agreeMesh = 0, agreeDepth = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
        // Light samples on the slab's lower face, away from the frame's edge by a texel or so.
        Vec3 target(rng.nextFloat() * 1.9f - 0.95f, 3.0f, rng.nextFloat() * 1.9f - 0.95f);
        if (std::abs(target.x) < 0.05f) continue;
        Vec3 d = target - origin;
        float len = length(d);
        bool exact = !accel.occluded(Ray{origin + Vec3(0, 1e-4f, 0), d / len, 0.0f, len * 0.999f});
        float byMesh = recordReachesMesh(cache, r, target, 1);
        ASSERT_GE(byMesh, 0.0f);
        agreeMesh += (byMesh >= 0.5f) == exact;
        agreeDepth += (recordSees(cache, r, target) >= 0.5f) == exact;
        ++n;
    }
    EXPECT_GT(double(agreeMesh) / n, 0.98);
    // The depth test sees through the frame: half the targets are wrong there.
    EXPECT_LT(double(agreeDepth) / n, 0.7);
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
struct CornellCache : test::CornellBoxCache {
    CornellCache() : CornellBoxCache(64, 400, 64, 7) {}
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

// Path tracing asks one record per extension or light sample, picked by w among the 3
// candidates with the highest w whose hemisphere holds the direction (RecordGrid::pick):
// over its random choice the answer must average to their w-weighted mean, so the estimate
// is unbiased with respect to SPEC 7's query.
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
        Vec3 dir = normalize(b.p - a.p);
        // The expected mean from the ranked candidates (weightedNearest), by their weights.
        uint32_t slots[3];
        float weights[3];
        Vec3 normals[3];
        size_t k = grid.weightedNearest(cache, a.p, na, 3, slots, weights, normals);
        double total = 0.0, mean = 0.0;
        bool answered = true;
        for (size_t i = 0; i < k; ++i) {
            if (dot(normals[i], dir) < 0.0f) continue;  // the pick's hemisphere test
            const float sees = recordSees(cache, slots[i], b.p);
            answered = answered && sees >= 0.0f;
            total += weights[i];
            mean += weights[i] * sees;
        }
        if (!(total > 0.0) || !answered) continue;
        mean /= total;
        // Stratified u: the average over the pick is exact up to the strata's width.
        constexpr int kStrata = 1000;
        double sum = 0.0;
        for (int s = 0; s < kStrata; ++s) {
            uint32_t slot = kInvalidId, serial = 0;
            ASSERT_TRUE(grid.pick(a.p, na, dir, (s + 0.5f) / kStrata, &slot, &serial));
            ASSERT_TRUE(RecordGrid::candidateIsCurrent(cache, slot, serial));
            sum += recordSees(cache, slot, b.p);
        }
        EXPECT_NEAR(sum / kStrata, mean, 2e-3) << "pair " << compared;
        partial += mean > 0.01 && mean < 0.99;
        ++compared;
    }
    EXPECT_GT(partial, 0);  // some pairs where the records disagree: the test has teeth
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

/// Fills every texel of record `slot`'s map with distance `t`.
void fillMap(VisibilityCache& cache, uint32_t slot, float t) {
    Texel* texels = cache.texels(slot);
    for (uint32_t i = 0; i < cache.layout().texelCount(); ++i) texels[i].distance = TexelDistance(t);
    cache.syncDistances(slot);
}

TEST(CacheQuery, AssignedWeightsAreNormalisedAndZeroWhereTheDirectionIsNotCaptured) {
    // Three records near a VPL at the origin: two face up, one faces down (it cannot see a
    // target above). Record 1's map is blocked everywhere, record 0's open.
    CacheConfig config;
    config.capacity = 3;
    config.mapResolution = 16;
    VisibilityCache cache(config);
    uint32_t open = cache.addRecord(Vec3(0.1f, 0, 0), Vec3(0, 1, 0));
    uint32_t blocked = cache.addRecord(Vec3(-0.1f, 0, 0), Vec3(0, 1, 0));
    uint32_t below = cache.addRecord(Vec3(0, 0, 0.1f), Vec3(0, -1, 0));
    fillMap(cache, open, kInfinity);
    fillMap(cache, blocked, 0.01f);
    fillMap(cache, below, kInfinity);
    AssignedRecords records;
    records.count = 3;
    const uint32_t slots[3] = {open, blocked, below};
    const float w[3] = {0.5f, 0.3f, 0.2f};
    for (int i = 0; i < 3; ++i) records.slot[i] = slots[i], records.weight[i] = w[i];

    float normalized[kAssignedRecords];
    const Vec3 above(0, 2, 0);
    float v = assignedVisibility(cache, records, above, Vec3(0, -1, 0), normalized);
    EXPECT_FLOAT_EQ(normalized[0] + normalized[1] + normalized[2], 1.0f);
    EXPECT_EQ(normalized[2], 0.0f) << "the record facing away does not capture the direction";
    EXPECT_FLOAT_EQ(normalized[0], 0.5f / 0.8f);
    EXPECT_FLOAT_EQ(normalized[1], 0.3f / 0.8f);
    EXPECT_FLOAT_EQ(v, 0.5f / 0.8f);  // the open record sees it, the blocked one does not

    // Below the up-facing records only the down-facing one answers: it alone weighs 1.
    v = assignedVisibility(cache, records, Vec3(0, -2, 0), Vec3(0, 1, 0), normalized);
    EXPECT_FLOAT_EQ(v, 1.0f);
    EXPECT_EQ(normalized[0], 0.0f);
    EXPECT_EQ(normalized[1], 0.0f);
    EXPECT_FLOAT_EQ(normalized[2], 1.0f);

    // No record captures a direction: -1 and all weights 0.
    records.count = 1;  // the open record alone
    v = assignedVisibility(cache, records, Vec3(0, -2, 0), Vec3(0, 1, 0), normalized);
    EXPECT_LT(v, 0.0f);
    for (float x : normalized) EXPECT_EQ(x, 0.0f);
}

TEST(CacheQuery, AssignRecordsFromTheGridMatchesTheKdTree) {
    test::CornellBoxCache c(32, 200, 16, 3);
    const VisibilityCache& cache = c.cache;
    RecordGrid grid(cache);
    int same = 0, n = 0;
    for (uint32_t slot : cache.liveSlots()) {
        const Record& r = cache.record(slot);
        Vec3 p = r.p + r.frame.t * (0.3f * cache.scale());
        AssignedRecords a = assignRecords(cache, &grid, p, r.n);
        AssignedRecords b = assignRecords(cache, nullptr, p, r.n);
        ASSERT_GT(a.count, 0);
        for (int i = 0; i + 1 < a.count; ++i) EXPECT_GE(a.weight[i], a.weight[i + 1]);
        same += a.slot[0] == b.slot[0];
        ++n;
    }
    // The grid keeps the best candidates at cell centres: the best record mostly agrees.
    EXPECT_GT(double(same) / n, 0.8);
}

TEST(CacheQuery, AssignRecordsLeavesOutRecordsWhosePlaneThePointIsBehind) {
    // A point in the gap under a sheet: the sheet's records, 3 cm above it, weigh more than
    // a floor record 60 cm away, but their maps see the room above the sheet.
    CacheConfig config;
    config.capacity = 8;
    config.mapResolution = 32;  // slope 4 / 32: the sheet's records lie at 0.29
    const Vec3 up(0, 1, 0), p(0, 0, 0);
    const Vec3 sheet[] = {{0.1f, 0.03f, 0}, {-0.1f, 0.03f, 0.05f}, {0, 0.03f, -0.12f}};
    auto cacheWith = [&](bool floorRecord) {
        auto cache = std::make_unique<VisibilityCache>(config);
        cache->setScale(1.0f);
        for (Vec3 at : sheet) cache->addRecord(at, up);
        if (floorRecord) cache->addRecord(Vec3(0.6f, 0, 0), up);
        return cache;
    };
    for (bool withGrid : {false, true}) {
        SCOPED_TRACE(withGrid ? "grid" : "k-d tree");
        auto cache = cacheWith(true);
        RecordGrid grid(*cache);
        const RecordGrid* g = withGrid ? &grid : nullptr;
        const uint32_t floorSlot = cache->liveSlots().back();
        uint32_t slots[3];
        float weights[3];
        // The ranking alone would take the sheet's three records.
        ASSERT_EQ(weightedNearest(*cache, p, up, 3, slots, weights), 3u);
        for (uint32_t s : slots) EXPECT_NE(s, floorSlot);

        AssignedRecords under = assignRecords(*cache, g, p, up);
        ASSERT_EQ(under.count, 1);
        EXPECT_EQ(under.slot[0], floorSlot);
        // Above the sheet the same records serve.
        AssignedRecords above = assignRecords(*cache, g, Vec3(0, 0.06f, 0), up);
        EXPECT_EQ(above.count, 3);
        for (int i = 0; i < above.count; ++i) EXPECT_NE(above.slot[i], floorSlot);

        // With no record in front the records stay: the paper's answer rather than none.
        auto sheetOnly = cacheWith(false);
        RecordGrid sheetGrid(*sheetOnly);
        EXPECT_EQ(assignRecords(*sheetOnly, withGrid ? &sheetGrid : nullptr, p, up).count, 3);
    }
}

TEST(CacheQuery, GridWeightsAreTheQueryWeightsOfTheRecords) {
    // The grid ranks its candidates from quantised copies of their positions and normals,
    // in vector lanes; the weights must still be queryWeight of the records themselves.
    test::CornellBoxCache c(32, 200, 16, 3);
    const VisibilityCache& cache = c.cache;
    RecordGrid grid(cache);
    Rng rng(4);
    int checked = 0;
    for (uint32_t slot : cache.liveSlots()) {
        const Record& r = cache.record(slot);
        Vec3 p = r.p + r.frame.t * ((rng.nextFloat() - 0.5f) * cache.scale()) +
                 r.frame.b * ((rng.nextFloat() - 0.5f) * cache.scale());
        uint32_t slots[3];
        float weights[3];
        size_t k = grid.weightedNearest(cache, p, r.n, 3, slots, weights);
        for (size_t i = 0; i < k; ++i) {
            const Record& c = cache.record(slots[i]);
            const float exact = queryWeight(p, r.n, c.p, c.n, 1.0f / cache.scale());
            EXPECT_NEAR(weights[i], exact, 0.02f + 0.02f * exact) << "record " << slots[i];
            ++checked;
        }
    }
    EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

TEST(CacheQuery, HalfBitsAtMostIsTheLargestHalfNotAbove) {
    // Stored distances are compared with it as bits. Against Imath's conversion (nearest,
    // stepped down where it rounded up): the largest half not above t for t in [2^-14, 2^16),
    // 0 below that and for t <= 0 or NaN, +inf from 2^16 on. Every 97th float bit pattern,
    // then the special values and boundaries by name.
    auto expected = [](float t) -> uint32_t {
        if (!(t >= 0x1p-14f)) return 0;
        if (t >= 65536.0f) return Imath::half(kInfinity).bits();
        Imath::half h(t);
        uint16_t b = h.bits();
        if (float(h) > t) --b;
        return b;
    };
    auto same = [&](uint32_t bits) {
        float t;
        std::memcpy(&t, &bits, sizeof t);
        return detail::halfBitsAtMost(t) == expected(t);
    };
    for (uint64_t b = 0; b <= 0xffffffffull; b += 97) ASSERT_TRUE(same(uint32_t(b))) << b;
    const uint32_t special[] = {
        0x00000000u, 0x80000000u,               // +0, -0
        0x7f800000u, 0xff800000u,               // +inf, -inf
        0x7fc00000u, 0xffc00000u,               // NaNs
        0x00000001u, 0x007fffffu,               // float subnormals
        0x38800000u, 0x387fffffu,               // 2^-14 (smallest normal half) and just below
        0x3f800000u, 0x3f800001u, 0x3f7fffffu,  // 1 and its neighbours
        0x477fe000u, 0x477fffffu, 0x47800000u,  // 65504 (largest half), above, 2^16
    };
    for (uint32_t bits : special) EXPECT_TRUE(same(bits)) << bits;
    EXPECT_EQ(detail::halfBitsAtMost(1e6f), 0x7c00u);
    EXPECT_EQ(detail::halfBitsAtMost(1.0f), 0x3c00u);
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

TEST(CacheQuery, BatchedLookupsAnswerAsSingleOnes) {
    // Instant radiosity looks up many pixels at once: the batched forms must agree with
    // mapSees and assignedVisibility target by target.
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    PerspectiveCamera camera(scene.camera, 32, 32);
    CacheConfig config;
    config.capacity = 100;
    config.mapResolution = 32;
    VisibilityCache cache(config);
    CacheRefiner(accel, cache, 3).build(camera);
    std::vector<uint32_t> live = cache.liveSlots();
    Rng rng(4);
    float x[kMaxBatch], y[kMaxBatch], z[kMaxBatch], nx[kMaxBatch], ny[kMaxBatch], nz[kMaxBatch];
    for (int round = 0; round < 20; ++round) {
        const Record& r = cache.record(live[rng.nextUint() % live.size()]);
        const int n = 200 + round % 4;  // the combining lanes' tail too
        for (int k = 0; k < n; ++k) {
            Vec3 d = sampleUniformSphere(rng.next2D());
            Vec3 p = r.p + d * (0.05f + rng.nextFloat());
            Vec3 nn = sampleUniformSphere(rng.next2D());
            x[k] = p.x, y[k] = p.y, z[k] = p.z, nx[k] = nn.x, ny[k] = nn.y, nz[k] = nn.z;
        }
        TargetBatch batch{x, y, z, nx, ny, nz, n};
        float out[kMaxBatch];
        uint32_t slot = live[size_t(round) % live.size()];
        const Record& rec = cache.record(slot);
        mapSeesBatch(cache.layout(), cache.distanceMap(slot), rec.p, rec.frame, batch, out);
        AssignedRecords records = assignRecords(cache, nullptr, r.p, r.n);
        float vis[kMaxBatch], utility[kAssignedRecords] = {}, expectedUtility[kAssignedRecords] = {};
        assignedVisibilityBatch(cache, records, batch, vis, utility);
        for (int k = 0; k < n; ++k) {
            Vec3 p(x[k], y[k], z[k]), nn(nx[k], ny[k], nz[k]);
            EXPECT_NEAR(out[k], recordSees(cache, slot, p, nn), 1e-4f) << k;
            float w[kAssignedRecords];
            EXPECT_NEAR(vis[k], assignedVisibility(cache, records, p, nn, w), 1e-4f) << k;
            for (int i = 0; i < kAssignedRecords; ++i) expectedUtility[i] += w[i];
        }
        for (int i = 0; i < kAssignedRecords; ++i)
            EXPECT_NEAR(utility[i], expectedUtility[i], 1e-3f * (1.0f + expectedUtility[i]));

        // With a mask (instant radiosity's lit pixels): utility and the uncaptured count
        // over the masked-in targets only, the visibility of every target unchanged.
        float sees[kAssignedRecords][kMaxBatch + kCombineLanes] = {};
        const float* rows[kAssignedRecords] = {sees[0], sees[1], sees[2]};
        float lit[kMaxBatch + kCombineLanes] = {}, masked[kMaxBatch + kCombineLanes];
        float maskedUtility[kAssignedRecords] = {}, expectedMasked[kAssignedRecords] = {};
        int expectedUncaptured = 0;
        for (int i = 0; i < records.count; ++i) {
            const Record& ri = cache.record(records.slot[i]);
            mapSeesBatch(cache.layout(), cache.distanceMap(records.slot[i]), ri.p, ri.frame, batch,
                         sees[i]);
        }
        for (int k = 0; k < n; ++k) {
            lit[k] = rng.nextFloat() < 0.5f ? 1.0f : 0.0f;
            Vec3 p(x[k], y[k], z[k]), nn(nx[k], ny[k], nz[k]);
            float w[kAssignedRecords];
            float expected = assignedVisibility(cache, records, p, nn, w);
            if (lit[k] > 0.0f) {
                for (int i = 0; i < kAssignedRecords; ++i) expectedMasked[i] += w[i];
                expectedUncaptured += expected < 0.0f;
            }
        }
        const int uncaptured = combineAssignedAnswers(records, rows, lit, n, masked, maskedUtility);
        EXPECT_EQ(uncaptured, expectedUncaptured);
        for (int k = 0; k < n; ++k) EXPECT_NEAR(masked[k], vis[k], 1e-6f) << k;
        for (int i = 0; i < kAssignedRecords; ++i)
            EXPECT_NEAR(maskedUtility[i], expectedMasked[i], 1e-3f * (1.0f + expectedMasked[i]));
    }
}

TEST(CacheQuery, RayPointChecksInLanesAreTheScalarChecks) {
    // snapBatch projects its ray points in lanes, extend one by one: both must check the
    // same entries against the same bits, or a batch and a single query would answer apart.
    test::CornellBoxCache box(32, 200, 128, 5);
    const std::vector<uint32_t> live = box.cache.liveSlots();
    Rng rng(9);
    for (int round = 0; round < 12; ++round) {
        static PointCheckBatch batch;
        batch.count = 0;
        std::vector<uint32_t> slots;
        std::vector<Vec3> points;
        const int n = 240 + round % 16;  // the lanes' tail too
        for (int k = 0; k < n; ++k) {
            const uint32_t slot = live[rng.nextUint() % live.size()];
            const Record& r = box.cache.record(slot);
            // Points all around the record (below its horizon too), near and far, and now
            // and then the record's own point.
            const Vec3 q = k % 37 == 0 ? r.p
                                       : r.p + sampleUniformSphere(rng.next2D()) *
                                                   (1e-3f + 2.0f * sqr(rng.nextFloat()));
            slots.push_back(slot);
            points.push_back(q);
            batch.add(r, q);
        }
        uint32_t entry[PointCheckBatch::kMax];
        uint16_t bits[PointCheckBatch::kMax];
        uint8_t valid[PointCheckBatch::kMax];
        pointChecksBatch(box.cache.layout(), batch, entry, bits, valid);
        int checked = 0;
        for (int k = 0; k < n; ++k) {
            const float along = 0.0f;
            PointCheck expected;
            const int count = pointChecks(box.cache, slots[size_t(k)], points[size_t(k)],
                                          Vec3(0, 0, 1), &along, 1, &expected);
            ASSERT_EQ(valid[k] != 0, count == 1) << k;
            if (count == 0) continue;
            ++checked;
            EXPECT_EQ(entry[k], expected.entry) << k;
            EXPECT_EQ(bits[k], expected.bits) << k;
        }
        EXPECT_GT(checked, n / 3);      // above the horizon: about half
        EXPECT_LT(checked, n * 3 / 4);  // below it, or at the record: left out
    }
}

}  // namespace
}  // namespace viscache
