#include "viscache/cache/record_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/cornell_cache.h"
#include "viscache/cache/grid_pick_lanes.h"
#include "support/highway_targets.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

using test::onEveryTarget;

/// Queries as path vertices make them: near records (within the scale, so that several
/// candidates compete), anywhere in and around the box (past the grid's bounds too), with
/// random normals and directions, and u at its ends as well.
std::vector<RecordGrid::PickQuery> randomQueries(const VisibilityCache& cache, size_t count) {
    Rng rng(11);
    const std::vector<uint32_t> slots = cache.liveSlots();
    std::vector<RecordGrid::PickQuery> queries(count);
    // Each draw in a statement of its own: the order of a call's arguments is unspecified.
    auto unitVector = [&] {
        const Vec2 u = rng.next2D();
        return sampleUniformSphere(u);
    };
    for (size_t i = 0; i < count; ++i) {
        RecordGrid::PickQuery& q = queries[i];
        if (i % 3 != 2) {
            const Record& r = cache.record(slots[rng.nextUint() % slots.size()]);
            const Vec3 away = unitVector();
            q.p = r.p + away * (rng.nextFloat() * cache.scale());
            q.n = i % 3 == 0 ? r.n : unitVector();
        } else {
            const float x = rng.nextFloat(), y = rng.nextFloat(), z = rng.nextFloat();
            q.p = Vec3(x, y, z) * 800.0f - Vec3(100.0f, 100.0f, 100.0f);
            q.n = unitVector();
        }
        q.dir = unitVector();
        q.u = i % 17 == 0 ? 0.0f : i % 19 == 0 ? kOneMinusEpsilon : rng.nextFloat();
    }
    return queries;
}

/// pick's choice for `q` (kInvalidId for none).
uint32_t scalarPick(const RecordGrid& grid, const RecordGrid::PickQuery& q,
                    float behindSlope = RecordGrid::kEitherSide) {
    uint32_t slot = kInvalidId, serial = 0;
    return grid.pick(q.p, q.n, q.dir, q.u, &slot, &serial, behindSlope) ? slot : kInvalidId;
}

TEST(RecordGrid, PickBatchChoosesWhatPickChooses) {
    // pickBatch works pick's arithmetic out in lanes, a query per lane; it must choose the
    // same record for every query (the same operations in the same order, no fused
    // multiply-adds), on every vector width, for any count (whole batches and a tail), with
    // and without the test of the candidates' planes.
    test::CornellBoxCache c(32, 200, 16, 3);
    const RecordGrid grid(c.cache);
    const std::vector<RecordGrid::PickQuery> queries = randomQueries(c.cache, 3001);
    std::vector<uint32_t> eitherSide(queries.size());
    for (size_t i = 0; i < queries.size(); ++i) eitherSide[i] = scalarPick(grid, queries[i]);
    for (const float behindSlope : {RecordGrid::kEitherSide, 1.0f / 32.0f}) {
        std::vector<uint32_t> expectedSlot(queries.size()), expectedSerial(queries.size(), 0);
        size_t found = 0, changed = 0;
        for (size_t i = 0; i < queries.size(); ++i) {
            const RecordGrid::PickQuery& q = queries[i];
            if (grid.pick(q.p, q.n, q.dir, q.u, &expectedSlot[i], &expectedSerial[i],
                          behindSlope)) {
                ++found;
            } else {
                expectedSlot[i] = kInvalidId;
                expectedSerial[i] = 0;
            }
            changed += expectedSlot[i] != eitherSide[i];
        }
        // Both outcomes occur: picks, and queries no candidate can answer; and the plane
        // test leaves out candidates that the queries would otherwise have picked.
        // Fewer with the plane test: the random normals put many points behind.
        ASSERT_GT(found, queries.size() / (behindSlope == RecordGrid::kEitherSide ? 4 : 5));
        ASSERT_LT(found, queries.size());
        if (behindSlope != RecordGrid::kEitherSide) {
            ASSERT_GT(changed, queries.size() / 50);
        }
        onEveryTarget([&] {
            for (size_t count : {size_t(1), size_t(17), size_t(64), queries.size()}) {
                std::vector<uint32_t> slot(count, 12345), serial(count, 12345);
                grid.pickBatch(queries.data(), count, slot.data(), serial.data(), behindSlope);
                for (size_t i = 0; i < count; ++i) {
                    ASSERT_EQ(slot[i], expectedSlot[i])
                        << "query " << i << " of " << count << ", slope " << behindSlope;
                    if (slot[i] != kInvalidId) {
                        ASSERT_EQ(serial[i], expectedSerial[i]) << i;
                    }
                }
            }
        });
    }
}

TEST(RecordGrid, PickBatchFlipsWherePickFlips) {
    // Random u rarely lands near a boundary between two candidates' intervals, where a
    // rounding of w or of the running sums one ulp apart from pick's would change the
    // choice. For each query, find by bisection over the floats the smallest u at which
    // pick's choice changes, and hold pickBatch to pick there and one float below.
    test::CornellBoxCache c(32, 200, 16, 3);
    const RecordGrid grid(c.cache);
    std::vector<RecordGrid::PickQuery> queries = randomQueries(c.cache, 600);
    std::vector<RecordGrid::PickQuery> atFlips;
    for (RecordGrid::PickQuery q : queries) {
        q.u = 0.0f;
        const uint32_t first = scalarPick(grid, q);
        q.u = kOneMinusEpsilon;
        if (first == kInvalidId || scalarPick(grid, q) == first) continue;
        float lo = 0.0f, hi = kOneMinusEpsilon;  // pick(lo) == first != pick(hi)
        while (std::nextafter(lo, 1.0f) < hi) {
            q.u = 0.5f * (lo + hi);
            if (q.u <= lo || q.u >= hi) q.u = std::nextafter(lo, 1.0f);
            (scalarPick(grid, q) == first ? lo : hi) = q.u;
        }
        q.u = hi;
        atFlips.push_back(q);
        q.u = lo;
        atFlips.push_back(q);
    }
    ASSERT_GT(atFlips.size(), 200u);
    onEveryTarget([&] {
        std::vector<uint32_t> slot(atFlips.size()), serial(atFlips.size());
        grid.pickBatch(atFlips.data(), atFlips.size(), slot.data(), serial.data());
        for (size_t i = 0; i < atFlips.size(); ++i)
            ASSERT_EQ(slot[i], scalarPick(grid, atFlips[i])) << "query " << i << ", u "
                                                             << atFlips[i].u;
    });
}

TEST(RecordGrid, PickLanesKeepTheFirstOfTiedCandidates) {
    // Four candidates with the same w (the same copy, in the query's tangent plane): pick
    // ranks ties in list order, so the three it chooses among are the first three, each
    // with a third of the interval. Worked out by hand, not by pick.
    CandidateList list{};
    for (int k = 0; k < kGridCandidates; ++k) {
        list.slot[k] = uint32_t(10 + k);
        list.normal[1][k] = 127;  // +y
    }
    GridPickBatch batch;
    const float us[] = {0.0f, 0.3f, 0.34f, 0.6f, 0.67f, kOneMinusEpsilon};
    const int expected[] = {0, 0, 1, 1, 2, 2};
    batch.count = GridPickBatch::kLanePadding;
    for (int i = 0; i < batch.count; ++i) {
        const int j = std::min(i, 5);
        batch.list[i] = 0;
        batch.ox[i] = 1.0f, batch.oy[i] = 0.0f, batch.oz[i] = 0.0f;  // 1 away along x
        batch.nx[i] = 0.0f, batch.ny[i] = 1.0f, batch.nz[i] = 0.0f;  // the same normal
        batch.dx[i] = 0.0f, batch.dy[i] = 1.0f, batch.dz[i] = 0.0f;
        batch.u[i] = us[j];
    }
    onEveryTarget([&] {
        int32_t chosen[GridPickBatch::kMax];
        pickLanes(&list, batch, 1.0f, 1.0f, RecordGrid::kEitherSide, chosen);
        for (int i = 0; i < 6; ++i) EXPECT_EQ(chosen[i], expected[i]) << "u " << us[i];
    });
}

TEST(RecordGrid, PickLanesLeaveOutCandidatesWhosePlaneThePointIsBehind) {
    // Three candidates facing +y one unit away along x: 0.5 above the query point (whose
    // plane it lies behind), level with it, and 0.5 below. With a slope of 1/32 the first
    // is never chosen, for any u; without it, it is for the lowest u. Worked out by hand.
    CandidateList list{};
    for (int k = 0; k < 3; ++k) {
        list.slot[k] = uint32_t(10 + k);
        list.normal[1][k] = 127;             // +y
        list.offset[1][k] = int16_t(1 - k);  // y = 0.5, 0, -0.5 at a step of 0.5
    }
    list.slot[3] = 13;  // no normal: w = 0, never chosen
    GridPickBatch batch;
    batch.count = GridPickBatch::kLanePadding;
    for (int i = 0; i < batch.count; ++i) {
        batch.list[i] = 0;
        batch.ox[i] = 1.0f, batch.oy[i] = 0.0f, batch.oz[i] = 0.0f;
        batch.nx[i] = 0.0f, batch.ny[i] = 1.0f, batch.nz[i] = 0.0f;
        batch.dx[i] = 0.0f, batch.dy[i] = 1.0f, batch.dz[i] = 0.0f;
        batch.u[i] = float(i) / float(batch.count);
    }
    onEveryTarget([&] {
        int32_t either[GridPickBatch::kMax], inFront[GridPickBatch::kMax];
        pickLanes(&list, batch, 0.5f, 1.0f, RecordGrid::kEitherSide, either);
        pickLanes(&list, batch, 0.5f, 1.0f, 1.0f / 32.0f, inFront);
        EXPECT_EQ(either[0], 0);
        for (int i = 0; i < batch.count; ++i) {
            EXPECT_NE(either[i], 3) << "u " << batch.u[i];
            EXPECT_TRUE(inFront[i] == 1 || inFront[i] == 2) << "u " << batch.u[i];
        }
        EXPECT_EQ(inFront[0], 1);
        EXPECT_EQ(inFront[batch.count - 1], 2);
    });
}

}  // namespace
}  // namespace viscache
