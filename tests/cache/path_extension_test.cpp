#include "viscache/cache/path_extension.h"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "support/cache_config.h"
#include "support/scene_factories.h"
#include "viscache/cache/map_renderer.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

// A closed room (floor, ceiling, four walls) with `inside` in it, under one camera.
Scene roomWith(std::pair<Vec3, Vec3> inside) {
    return test::makeBoxScene({{Vec3(-3, -0.1f, -3), Vec3(3, 0, 3)},
                               {Vec3(-3, 2.5f, -3), Vec3(3, 2.6f, 3)},
                               {Vec3(-3.1f, 0, -3), Vec3(-3, 2.5f, 3)},
                               {Vec3(3, 0, -3), Vec3(3.1f, 2.5f, 3)},
                               {Vec3(-3, 0, -3.1f), Vec3(3, 2.5f, -3)},
                               {Vec3(-3, 0, 3), Vec3(3, 2.5f, 3.1f)},
                               inside},
                              Vec3(0, 1, 2.5f), Vec3(0, 0, 0));
}

// A room with a box on its floor; one record on the floor at the origin (or, given, another
// box and the record's place facing up).
struct RoomWithRecord {
    Scene scene;
    EmbreeScene accel{scene};
    VisibilityCache cache{test::cacheConfig(1, 128)};
    uint32_t record;
    std::unique_ptr<RecordGrid> grid;

    explicit RoomWithRecord(std::pair<Vec3, Vec3> inside = {Vec3(0.5f, 0, -0.5f),
                                                            Vec3(1.5f, 0.8f, 0.5f)},
                            Vec3 recordAt = Vec3(0, 0, 0))
        : scene(roomWith(inside)) {
        record = cache.addRecord(recordAt, Vec3(0, 1, 0));
        MapRenderer(accel, cache).render(record);
        cache.setScale(1.0f);
        grid = std::make_unique<RecordGrid>(cache);
    }
};

// From the record's own position, a snapped vertex is the exact hit up to the texel's
// quantisation of the direction.
TEST(PathExtension, SnapAtTheRecordFindsTheExactHit) {
    RoomWithRecord room;
    PathExtender extender(room.accel, room.cache, *room.grid);
    Rng rng(3);
    int close = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 dir = Frame::fromNormal(Vec3(0, 1, 0)).toWorld(sampleCosineHemisphere(rng.next2D()));
        CachedHit snapped, exact;
        bool s =
            extender.extend(Vec3(0, 0, 0), Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnap, &snapped);
        bool e =
            extender.extend(Vec3(0, 0, 0), Vec3(0, 1, 0), dir, 0.5f, LookupMode::kOracle, &exact);
        ASSERT_EQ(s, e);  // the room is closed: both always hit
        ASSERT_NE(snapped.record, kInvalidId);
        float d = distance(Vec3(0, 0, 0), exact.surface.p);
        // A texel spans at most 4 / R radians: the snapped point is within a few texels.
        close += distance(snapped.surface.p, exact.surface.p) < 0.1f * d;
        EXPECT_EQ(snapped.surface.materialId, exact.surface.materialId);
        ++n;
    }
    EXPECT_GT(double(close) / n, 0.97);
}

// Away from the record, marching the true ray through its height field finds the hit the
// ray makes, where snapping (the record's own view along d) is off by the parallax.
TEST(PathExtension, MarchCorrectsTheParallaxOfSnap) {
    RoomWithRecord room;
    PathExtender extender(room.accel, room.cache, *room.grid);
    Rng rng(4);
    const Vec3 x(0.3f, 0.0f, 0.2f);
    double marchError = 0, snapError = 0;
    int marchClose = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 dir = Frame::fromNormal(Vec3(0, 1, 0)).toWorld(sampleCosineHemisphere(rng.next2D()));
        CachedHit marched, snapped, exact;
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kOracle, &exact));
        bool m = extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kMarch, &marched);
        extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnap, &snapped);
        float d = distance(x, exact.surface.p);
        if (m) {
            marchError += distance(marched.surface.p, exact.surface.p) / d;
            marchClose += distance(marched.surface.p, exact.surface.p) < 0.1f * d;
        }
        snapError += distance(snapped.surface.p, exact.surface.p) / d;
        ++n;
    }
    // Rays the record cannot see (behind the box) may miss; most are found, and closer.
    EXPECT_GT(double(marchClose) / n, 0.85);
    EXPECT_LT(marchError, snapError);
}

// Away from the record, the checked snap lands where x's own ray meets the surface (the
// room's faces are planes), and on the side x sees: the paper's snap (the record's view
// along d) is off by the parallax and by the texel's quantisation of d.
TEST(PathExtension, CheckedSnapFindsTheHitOfTheRayFromX) {
    RoomWithRecord room;
    PathExtender extender(room.accel, room.cache, *room.grid);
    Rng rng(5);
    const Vec3 x(0.3f, 0.0f, 0.2f);
    int checkedClose = 0, paperClose = 0, inFront = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 dir = Frame::fromNormal(Vec3(0, 1, 0)).toWorld(sampleCosineHemisphere(rng.next2D()));
        CachedHit checked, paper, exact;
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kOracle, &exact));
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnap, &checked));
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnapPaper, &paper));
        const float d = distance(x, exact.surface.p);
        checkedClose += distance(checked.surface.p, exact.surface.p) < 0.01f * d;
        paperClose += distance(paper.surface.p, exact.surface.p) < 0.01f * d;
        // On x's side of the surface: a shadow ray from the vertex does not start inside it.
        inFront += dot(checked.surface.p - exact.surface.p, dir) <= 0.0f;
        ++n;
    }
    // Rays that clip the box's top edge between two checked points stay wrong (3% here).
    EXPECT_GT(double(checkedClose) / n, 0.93);
    EXPECT_GT(double(inFront) / n, 0.9);
    EXPECT_LT(double(paperClose) / n, 0.5);
}

// Where x's ray meets a surface the record does not see there (the box hides it, or the
// plane it would extend ends at an edge), the check hands the query to an exact ray.
TEST(PathExtension, CheckedSnapFallsBackToExactRaysWhereTheRecordSeesOtherwise) {
    RoomWithRecord room;
    PathExtender extender(room.accel, room.cache, *room.grid);
    // Just beside the box's side, looking past its top edge from below: the record at the
    // origin sees the box's side there, x sees the wall behind it over the box.
    const Vec3 x(0.45f, 0.0f, 0.0f);
    int exactAnswers = 0, wrong = 0, paperWrong = 0, n = 0;
    Rng rng(6);
    for (int i = 0; i < 500; ++i) {
        Vec3 dir = Frame::fromNormal(Vec3(0, 1, 0)).toWorld(sampleCosineHemisphere(rng.next2D()));
        CachedHit checked, paper, exact;
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kOracle, &exact));
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnap, &checked));
        ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnapPaper, &paper));
        exactAnswers += checked.record == kInvalidId;
        wrong += distance(checked.surface.p, exact.surface.p) > 0.05f * distance(x, exact.surface.p);
        paperWrong += distance(paper.surface.p, exact.surface.p) > 0.05f * distance(x, exact.surface.p);

        ++n;
    }
    EXPECT_GT(exactAnswers, n / 10);
    // Rays that clip the box's edge between two checked points stay wrong: 3% here, 5.4%
    // with ray points only down to the record's distance from the ray (the box's side is
    // nearer to x than that).
    EXPECT_LT(double(wrong) / n, 0.04) << wrong << " of " << n;
    EXPECT_LT(wrong * 10, paperWrong);
}

// A sheet 0.1 above the floor, its record on top. From the floor under the sheet the
// record's view (the room above) is not x's, and its ray points lie below the record's
// horizon, where they tell nothing: a checked snap must leave such an x to exact rays (it
// lies behind the record's plane), while the paper's snap answers from the record anyway.
// On the sheet, beside the record, the checked snaps answer.
TEST(PathExtension, CheckedSnapsLeavePointsBehindTheRecordsPlaneToExactRays) {
    // The sheet 0.02 thick; its record on its top.
    RoomWithRecord room({Vec3(-1, 0.1f, -1), Vec3(1, 0.12f, 1)}, Vec3(0, 0.12f, 0));
    PathExtender extender(room.accel, room.cache, *room.grid);
    Rng rng(9);
    for (const bool underSheet : {true, false}) {
        const Vec3 x = underSheet ? Vec3(0.3f, 0.0f, 0.2f) : Vec3(0.3f, 0.12f, 0.2f);
        int cached = 0, wrong = 0, paperWrong = 0, n = 0;
        for (int i = 0; i < 500; ++i) {
            const Vec3 dir =
                Frame::fromNormal(Vec3(0, 1, 0)).toWorld(sampleCosineHemisphere(rng.next2D()));
            CachedHit checked, paper, exact;
            ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kOracle, &exact));
            ASSERT_TRUE(extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnap, &checked));
            const bool paperHit =
                extender.extend(x, Vec3(0, 1, 0), dir, 0.5f, LookupMode::kSnapPaper, &paper);
            const float d = distance(x, exact.surface.p);
            cached += checked.record != kInvalidId;
            wrong += distance(checked.surface.p, exact.surface.p) > 0.05f * d;
            paperWrong += !paperHit || distance(paper.surface.p, exact.surface.p) > 0.05f * d;
            ++n;
        }
        if (underSheet) {
            EXPECT_EQ(cached, 0);
            EXPECT_EQ(wrong, 0);
            EXPECT_GT(paperWrong, n / 2);  // what the record would have answered
        } else {
            EXPECT_GT(cached, n * 9 / 10);
            EXPECT_LT(double(wrong) / n, 0.05);
        }
    }
}

// Reports name a lookup mode as the command line does: each name parses back to its mode.
TEST(PathExtension, LookupModeNamesParseBack) {
    for (const LookupMode mode :
         {LookupMode::kSnap, LookupMode::kSnapPaper, LookupMode::kMarch, LookupMode::kOracle}) {
        const std::optional<LookupMode> parsed = parseLookupMode(lookupModeName(mode));
        ASSERT_TRUE(parsed.has_value()) << lookupModeName(mode);
        EXPECT_EQ(*parsed, mode) << lookupModeName(mode);
    }
}

// snapBatch answers a group's queries together and traces the ones the cache cannot answer
// as one stream at the end: each answer must still be extend()'s for that query alone, in
// its place, exact fallbacks and escapes included, across groups of kSnapGroup.
TEST(PathExtension, ABatchOfSnapsAnswersAsEachQueryAlone) {
    RoomWithRecord room;
    PathExtender extender(room.accel, room.cache, *room.grid);
    std::vector<PathExtender::Query> queries;
    Rng rng(8);
    for (int i = 0; i < 3 * int(PathExtender::kSnapGroup) + 17; ++i) {
        // Points on the floor around the record and the box, looking up into the room;
        // every fifth from the ceiling, down (the record cannot answer: its lower side).
        const bool fromCeiling = i % 5 == 2;
        const Vec3 n = fromCeiling ? Vec3(0, -1, 0) : Vec3(0, 1, 0);
        const Vec3 x(4.0f * rng.nextFloat() - 2.0f, fromCeiling ? 2.5f : 0.0f,
                     4.0f * rng.nextFloat() - 2.0f);
        const Vec3 dir = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next2D()));
        queries.push_back({x, n, dir, rng.nextFloat()});
    }
    for (const bool paper : {false, true}) {
        const LookupMode mode = paper ? LookupMode::kSnapPaper : LookupMode::kSnap;
        std::vector<CachedHit> hits(queries.size());
        std::unique_ptr<bool[]> found(new bool[queries.size()]);
        extender.snapBatch(queries.data(), queries.size(), hits.data(), found.get(), mode);
        int exactAnswers = 0, cachedAnswers = 0;
        for (size_t i = 0; i < queries.size(); ++i) {
            const PathExtender::Query& q = queries[i];
            CachedHit alone;
            const bool aloneFound = extender.extend(q.x, q.n, q.dir, q.u, mode, &alone);
            ASSERT_EQ(found[i], aloneFound) << "query " << i << (paper ? " paper" : " checked");
            if (!aloneFound) continue;
            EXPECT_EQ(hits[i].record, alone.record) << "query " << i;
            EXPECT_EQ(hits[i].surface.p, alone.surface.p) << "query " << i;
            EXPECT_EQ(hits[i].surface.meshId, alone.surface.meshId) << "query " << i;
            (alone.record == kInvalidId ? exactAnswers : cachedAnswers)++;
        }
        EXPECT_GT(exactAnswers, 20) << (paper ? "paper" : "checked");
        EXPECT_GT(cachedAnswers, 50) << (paper ? "paper" : "checked");
    }
}

}  // namespace
}  // namespace viscache
