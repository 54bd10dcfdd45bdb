#include "viscache/cache/record_grid.h"

#include <gtest/gtest.h>

#include <vector>

#include "support/cornell_cache.h"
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
    for (size_t i = 0; i < count; ++i) {
        RecordGrid::PickQuery& q = queries[i];
        if (i % 3 != 2) {
            const Record& r = cache.record(slots[rng.nextUint() % slots.size()]);
            q.p = r.p + sampleUniformSphere(rng.next2D()) * (rng.nextFloat() * cache.scale());
            q.n = i % 3 == 0 ? r.n : sampleUniformSphere(rng.next2D());
        } else {
            q.p = Vec3(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()) * 800.0f -
                  Vec3(100.0f, 100.0f, 100.0f);
            q.n = sampleUniformSphere(rng.next2D());
        }
        q.dir = sampleUniformSphere(rng.next2D());
        q.u = i % 17 == 0 ? 0.0f : i % 19 == 0 ? kOneMinusEpsilon : rng.nextFloat();
    }
    return queries;
}

TEST(RecordGrid, PickBatchChoosesWhatPickChooses) {
    // pickBatch works pick's arithmetic out in lanes, a query per lane; it must choose the
    // same record for every query (the same operations in the same order, no fused
    // multiply-adds), on every vector width, for any count (whole batches and a tail).
    test::CornellBoxCache c(32, 200, 16, 3);
    const RecordGrid grid(c.cache);
    const std::vector<RecordGrid::PickQuery> queries = randomQueries(c.cache, 3001);
    std::vector<uint32_t> expectedSlot(queries.size()), expectedSerial(queries.size(), 0);
    size_t found = 0;
    for (size_t i = 0; i < queries.size(); ++i) {
        const RecordGrid::PickQuery& q = queries[i];
        if (grid.pick(q.p, q.n, q.dir, q.u, &expectedSlot[i], &expectedSerial[i]))
            ++found;
        else
            expectedSlot[i] = kInvalidId, expectedSerial[i] = 0;
    }
    // Both outcomes occur: picks, and queries no candidate can answer.
    ASSERT_GT(found, queries.size() / 4);
    ASSERT_LT(found, queries.size());
    onEveryTarget([&] {
        for (size_t count : {size_t(1), size_t(17), size_t(64), queries.size()}) {
            std::vector<uint32_t> slot(count, 12345), serial(count, 12345);
            grid.pickBatch(queries.data(), count, slot.data(), serial.data());
            for (size_t i = 0; i < count; ++i) {
                ASSERT_EQ(slot[i], expectedSlot[i]) << "query " << i << " of " << count;
                if (slot[i] != kInvalidId) ASSERT_EQ(serial[i], expectedSerial[i]) << i;
            }
        }
    });
}

}  // namespace
}  // namespace viscache
