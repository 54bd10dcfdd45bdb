#include "viscache/render/pixel_end_answers.h"

#include <gtest/gtest.h>

#include <vector>

#include "support/cornell_cache.h"
#include "support/sheet_over_floor.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/cache/record_grid.h"
#include "viscache/render/ir_lanes.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

Vpl vplAt(Vec3 p, Vec3 ng) {
    Vpl v;
    v.p = p;
    v.ng = ng;
    v.frame = Frame::fromNormal(ng);
    return v;
}

TEST(PixelEndAnswers, AVplHiddenFromItsRecordIsUnseen) {
    // test::SheetOverFloor: a VPL on the floor under the sheet is hidden from the record,
    // one beside the sheet is not (exact rays from the record say so too).
    const test::SheetOverFloor sheet;
    const Vec3 origin = sheet.origin, up(0, 1, 0);
    const uint32_t r = sheet.record;
    const std::vector<Vpl> vpls = {vplAt(Vec3(0, 0, 6), up), vplAt(Vec3(4, 0, 6), up)};
    AssignedRecords records;
    records.slot[0] = r;
    records.weight[0] = 1.0f;
    records.count = 1;
    UnseenVpls unseen;
    unseen.find(sheet.cache, vpls, {records, records});
    for (size_t i = 0; i < vpls.size(); ++i) {
        const Vec3 d = vpls[i].p - origin;
        const float len = length(d);
        const bool hidden = sheet.accel.occluded(Ray{origin, d / len, 0.0f, len * 0.999f});
        EXPECT_EQ(unseen.index[i] >= 0, hidden) << "VPL " << i;
    }
    ASSERT_EQ(unseen.count(), 1);
    EXPECT_EQ(unseen.z[0], 6.0f);
    EXPECT_EQ(unseen.ny[0], 1.0f);
}

TEST(PixelEndAnswers, EachPixelTakesItsOwnRecordsAnswer) {
    // A tile of camera hits against VPLs on the Cornell box's surfaces: each pixel's answer
    // for each VPL that faces it is recordSees from the record assignRecords ranks first
    // for the pixel (-1 where that does not capture the VPL, or the pixel has none), and the
    // lanes' pixelEndVisibility reads those answers back, counting the lit pixels left
    // without one and the answered pairs of each pixel.
    const int size = 16;
    test::CornellBoxCache c(size, 64, 32, 1);
    const RecordGrid grid(c.cache);
    Rng rng(3);
    auto surfacePoint = [&](float px, float py, Vec3* p, Vec3* ng) {
        SurfaceHit hit;
        Ray ray = c.camera.generateRay(px, py);
        if (!c.accel.intersect(ray, &hit)) return false;
        *p = hit.p;
        *ng = dot(ray.dir, hit.ng) > 0 ? -hit.ng : hit.ng;
        return true;
    };
    std::vector<Vpl> vpls;
    while (vpls.size() < 40) {
        Vec3 p, ng;
        if (surfacePoint(rng.nextFloat() * size, rng.nextFloat() * size, &p, &ng))
            vpls.push_back(vplAt(p + ng * 1e-3f, ng));
    }
    UnseenVpls unseen;  // all of them
    unseen.index.resize(vpls.size());
    for (size_t u = 0; u < vpls.size(); ++u) unseen.add(u, vpls[u].p, vpls[u].ng);
    const int padded = 2 * kIrChunk, count = padded - 5;
    std::vector<float> px, py, pz, gx, gy, gz;
    std::vector<Vec3> pixels, normals;
    while (int(pixels.size()) < count) {
        Vec3 p, ng;
        if (!surfacePoint(rng.nextFloat() * size, rng.nextFloat() * size, &p, &ng)) continue;
        pixels.push_back(p), normals.push_back(ng);
        px.push_back(p.x), py.push_back(p.y), pz.push_back(p.z);
        gx.push_back(ng.x), gy.push_back(ng.y), gz.push_back(ng.z);
    }
    PixelEndAnswers answers;
    answers.compute(c.cache, grid, unseen, px.data(), py.data(), pz.data(), gx.data(), gy.data(),
                    gz.data(), count, padded);
    ASSERT_EQ(answers.record.size(), size_t(padded));
    int captured = 0;
    std::vector<float> answered(size_t(padded), 0.0f);
    for (int u = 0; u < unseen.count(); ++u) {
        const float* row = answers.answersFor(u);
        // Some pixels unlit; none lit that lies behind the VPL's surface (its G is 0).
        std::vector<float> G(size_t(padded), 0.0f);
        for (int i = 0; i < count; ++i)
            if ((i + u) % 3 && dot(vpls[u].ng, pixels[i] - vpls[u].p) > 0.0f) G[size_t(i)] = 1.0f;
        std::vector<float> visibility(static_cast<size_t>(padded)), litLeft(visibility.size());
        std::vector<uint8_t> leftChunks(size_t(padded / kIrChunk));
        const int missed =
            pixelEndVisibility(answers.record.data(), row, G.data(), padded, visibility.data(),
                               litLeft.data(), answers.answered.data(), leftChunks.data());
        int expectedMissed = 0;
        std::vector<uint8_t> expectedLeft(leftChunks.size(), 0);
        for (int i = 0; i < padded; ++i) {
            const float answer = row[answers.record[i]];
            EXPECT_EQ(visibility[i], answer < 0.0f ? -1.0f : answer);
            EXPECT_EQ(litLeft[i], answer < 0.0f ? G[i] : 0.0f);
            expectedMissed += answer < 0.0f && G[i] > 0.0f;
            expectedLeft[size_t(i / kIrChunk)] |= answer < 0.0f && G[i] > 0.0f;
            answered[size_t(i)] += answer >= 0.0f && G[i] > 0.0f;
            if (i >= count || dot(vpls[u].ng, pixels[i] - vpls[u].p) <= 0.0f) continue;
            float expected = -1.0f;
            const AssignedRecords own = assignRecords(c.cache, &grid, pixels[i], normals[i]);
            if (own.count > 0) expected = recordSees(c.cache, own.slot[0], vpls[u].p, vpls[u].ng);
            if (expected < 0.0f) expected = -1.0f;
            EXPECT_NEAR(answer, expected, 1e-5f) << "pixel " << i << " VPL " << u;
            captured += expected >= 0.0f;
        }
        EXPECT_EQ(missed, expectedMissed) << "VPL " << u;
        EXPECT_EQ(leftChunks, expectedLeft) << "VPL " << u;
    }
    EXPECT_EQ(answers.answered, answered);
    EXPECT_GT(captured, count * unseen.count() / 4);
}

}  // namespace
}  // namespace viscache
