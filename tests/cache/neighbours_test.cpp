#include "viscache/cache/neighbours.h"

#include <gtest/gtest.h>

#include <cmath>

#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

TEST(NeighbourWeight, EachFactorKeepsItInTheUnitInterval) {
    Rng rng(4);
    for (int i = 0; i < 10000; ++i) {
        Vec3 p(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        Vec3 q(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        float w = neighbourWeight(p, sampleUniformSphere(rng.next2D()), q,
                                  sampleUniformSphere(rng.next2D()), 0.3f);
        ASSERT_GE(w, 0.0f);
        ASSERT_LE(w, 1.0f);
    }
}

TEST(NeighbourWeight, IsSymmetricForEqualNormals) {
    Rng rng(5);
    for (int i = 0; i < 1000; ++i) {
        Vec3 p(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        Vec3 q(rng.nextFloat(), rng.nextFloat(), rng.nextFloat());
        Vec3 n = sampleUniformSphere(rng.next2D());
        EXPECT_NEAR(neighbourWeight(p, n, q, n, 0.5f), neighbourWeight(q, n, p, n, 0.5f), 1e-6f);
    }
}

TEST(NeighbourWeight, OppositeNormalsAndTheRecordItselfNeverLink) {
    Vec3 n(0, 0, 1);
    EXPECT_EQ(neighbourWeight(Vec3(0, 0, 0), n, Vec3(0.1f, 0, 0), -n, 1.0f), 0.0f);
    EXPECT_EQ(neighbourWeight(Vec3(0, 0, 0), n, Vec3(0, 0, 0), n, 1.0f), 0.0f);
    // Perpendicular normals: the orientation factor max(0, n.n')^4 is zero too.
    EXPECT_EQ(neighbourWeight(Vec3(0, 0, 0), n, Vec3(0.1f, 0, 0), Vec3(1, 0, 0), 1.0f), 0.0f);
}

TEST(NeighbourWeight, FallsMonotonicallyWithDistanceAndIsSteepFirst) {
    Vec3 n(0, 0, 1);
    float previous = 1.0f;
    for (float d = 0.01f; d < 10.0f; d *= 1.5f) {
        float w = neighbourWeight(Vec3(0, 0, 0), n, Vec3(d, 0, 0), n, 1.0f);
        EXPECT_LT(w, previous) << "d " << d;
        previous = w;
    }
    // 1 / (1 + d/s): halving at d = s, steep at first, then flattening.
    EXPECT_NEAR(neighbourWeight(Vec3(0, 0, 0), n, Vec3(1, 0, 0), n, 1.0f), 0.5f, 1e-6f);
}

TEST(NeighbourWeight, PenalisesOffsetsAlongTheNormal) {
    Vec3 n(0, 0, 1);
    float inPlane = neighbourWeight(Vec3(0, 0, 0), n, Vec3(0.1f, 0, 0), n, 1.0f);
    float above = neighbourWeight(Vec3(0, 0, 0), n, Vec3(0, 0, 0.1f), n, 1.0f);
    float diagonal = neighbourWeight(Vec3(0, 0, 0), n, Vec3(0.0707f, 0, 0.0707f), n, 1.0f);
    EXPECT_EQ(above, 0.0f);
    EXPECT_GT(inPlane, diagonal);
    EXPECT_GT(diagonal, above);
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

TEST(QueryWeight, IsWAwayFromTheRecordAndItsOrientationAtIt) {
    Vec3 n(0, 0, 1), tilted = normalize(Vec3(0, 0.6f, 0.8f));
    EXPECT_FLOAT_EQ(queryWeight(Vec3(0, 0, 0), n, Vec3(0.3f, 0, 0), n, 1.0f),
                    neighbourWeight(Vec3(0, 0, 0), n, Vec3(0.3f, 0, 0), n, 1.0f));
    // At the record itself w is 0 (no self-links), but the record is the best stand-in.
    EXPECT_NEAR(queryWeight(Vec3(0, 0, 0), n, Vec3(0, 0, 0), tilted, 1.0f), std::pow(0.8f, 4.0f), 1e-6f);
    EXPECT_EQ(queryWeight(Vec3(0, 0, 0), n, Vec3(0, 0, 0), -n, 1.0f), 0.0f);
}

}  // namespace
}  // namespace viscache
