#include "viscache/render/ir_lanes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "support/highway_targets.h"

namespace viscache {
namespace {

// ir_lanes may fuse multiplies and adds (it is not built with -ffp-contract=off), so the
// lanes agree with the scalar functions to rounding, not to the bit.
bool close(Vec3 a, Vec3 b) { return length(a - b) <= 1e-6f * std::max(1.0f, length(b)); }

constexpr int kPoints = 3 * kIrChunk;

using test::onEveryTarget;

TEST(IrLanes, DirectionsTowardsAreTheScalarNormalize) {
    onEveryTarget([] {
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-3.0f, 3.0f);
        std::vector<float> x(kPoints), y(kPoints), z(kPoints), ux(kPoints), uy(kPoints),
            uz(kPoints);
        for (int i = 0; i < kPoints; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = u(rng);
        const Vec3 target(0.3f, -1.7f, 2.9f);
        directionsTowards(x.data(), y.data(), z.data(), kPoints, target, ux.data(), uy.data(),
                          uz.data());
        for (int i = 0; i < kPoints; ++i) {
            const Vec3 expected = normalize(target - Vec3(x[i], y[i], z[i]));
            EXPECT_TRUE(close(Vec3(ux[i], uy[i], uz[i]), expected)) << "point " << i;
        }
    });
}

TEST(IrLanes, ToLocalIsTheFramesToLocal) {
    onEveryTarget([] {
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(-1.0f, 1.0f);
        const Frame frame = Frame::fromNormal(normalize(Vec3(0.2f, -0.5f, 0.8f)));
        std::vector<float> x(kPoints), y(kPoints), z(kPoints), lx(kPoints), ly(kPoints),
            lz(kPoints);
        for (int i = 0; i < kPoints; ++i) x[i] = u(rng), y[i] = u(rng), z[i] = u(rng);
        toLocal(x.data(), y.data(), z.data(), kPoints, frame, lx.data(), ly.data(), lz.data());
        for (int i = 0; i < kPoints; ++i) {
            const Vec3 expected = frame.toLocal(Vec3(x[i], y[i], z[i]));
            EXPECT_TRUE(close(Vec3(lx[i], ly[i], lz[i]), expected)) << "direction " << i;
        }
        // In place, as the glossy VPLs' batch uses it.
        toLocal(x.data(), y.data(), z.data(), kPoints, frame, x.data(), y.data(), z.data());
        EXPECT_EQ(std::memcmp(x.data(), lx.data(), kPoints * sizeof(float)), 0);
        EXPECT_EQ(std::memcmp(z.data(), lz.data(), kPoints * sizeof(float)), 0);
    });
}

TEST(IrLanes, LitAmongKeepsTheLitPixelsInOrder) {
    onEveryTarget([] {
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        std::vector<float> GV(4 * kIrChunk);
        for (float& v : GV) {
            const float r = u(rng);
            v = r < 0.4f ? 0.0f : r < 0.5f ? -r : r;  // unlit, negative (never lit) or lit
        }
        GV[5] = std::numeric_limits<float>::quiet_NaN();  // not lit either
        for (const int count : {0, 1, kIrChunk - 1, kIrChunk, 2 * kIrChunk + 5}) {
            std::vector<int32_t> pixels(static_cast<size_t>(count) + 1);  // never null
            for (int k = 0; k < count; ++k) pixels[size_t(k)] = int32_t((k * 7 + 3) % GV.size());
            // Exactly `count` entries of room, as the contract says (ASan builds check it).
            std::vector<int32_t> which(static_cast<size_t>(count));
            std::vector<float> gv(static_cast<size_t>(count));
            const int n = litAmong(GV.data(), pixels.data(), count, which.data(), gv.data());
            std::vector<int32_t> expected;
            for (int k = 0; k < count; ++k)
                if (GV[size_t(pixels[size_t(k)])] > 0.0f) expected.push_back(k);
            ASSERT_EQ(n, int(expected.size())) << count << " pixels";
            // Without a pixel list: the first `count` pixels themselves.
            std::vector<int32_t> first(static_cast<size_t>(count));
            const int m = litAmong(GV.data(), nullptr, count, first.data(), gv.data());
            int expectedFirst = 0;
            for (int k = 0; k < count; ++k) {
                if (!(GV[size_t(k)] > 0.0f)) continue;
                ASSERT_LT(expectedFirst, m);
                EXPECT_EQ(first[size_t(expectedFirst++)], k);
            }
            EXPECT_EQ(m, expectedFirst);
            litAmong(GV.data(), pixels.data(), count, which.data(), gv.data());
            for (int k = 0; k < n; ++k) {
                EXPECT_EQ(which[size_t(k)], expected[size_t(k)]);
                EXPECT_EQ(gv[size_t(k)], GV[size_t(pixels[size_t(expected[size_t(k)])])]);
            }
        }
    });
}

}  // namespace
}  // namespace viscache
