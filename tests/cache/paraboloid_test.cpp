#include "viscache/cache/paraboloid.h"

#include <gtest/gtest.h>

#include "viscache/cache/map_layout.h"
#include "viscache/util/error.h"

namespace viscache {
namespace {

TEST(Paraboloid, EveryTexelCentreRoundTrips) {
    for (int R : {8, 127, 128}) {
        for (int iy = 0; iy < R; ++iy)
            for (int ix = 0; ix < R; ++ix) {
                if (!paraboloid::texelInDisc(ix, iy, R)) continue;
                Vec3 d = paraboloid::toDirection(paraboloid::texelCentre(ix, iy, R));
                ASSERT_NEAR(length(d), 1.0f, 1e-5f);
                ASSERT_GE(d.z, 0.0f);
                int jx, jy;
                paraboloid::texelOf(d, R, &jx, &jy);
                ASSERT_EQ(jx, ix) << "R " << R << " texel " << ix << "," << iy;
                ASSERT_EQ(jy, iy) << "R " << R << " texel " << ix << "," << iy;
            }
    }
}

TEST(MapLayout, CountsTheDiscTexelsWithoutBuildingTheLayout) {
    // texelCountFor is what cache files are checked against before a layout is built.
    for (int R : {2, 3, 4, 7, 32, 129, 1000}) {
        uint32_t inDisc = 0;
        for (int iy = 0; iy < R; ++iy)
            for (int ix = 0; ix < R; ++ix) inDisc += paraboloid::texelInDisc(ix, iy, R);
        EXPECT_EQ(MapLayout::texelCountFor(R), inDisc) << "R " << R;
        EXPECT_EQ(MapLayout(R).texelCount(), inDisc) << "R " << R;
    }
    EXPECT_THROW(MapLayout::texelCountFor(1), Error);
    EXPECT_THROW(MapLayout::texelCountFor(4097), Error);
}

TEST(Paraboloid, SpecFormulasForKnownDirections) {
    Vec2 up = paraboloid::fromDirection(Vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(up.x, 0.0f);
    EXPECT_FLOAT_EQ(up.y, 0.0f);
    Vec2 horizon = paraboloid::fromDirection(Vec3(1, 0, 0));  // the rim of the disc
    EXPECT_FLOAT_EQ(horizon.x, 1.0f);
    Vec2 diag = paraboloid::fromDirection(normalize(Vec3(0, 1, 1)));
    EXPECT_NEAR(diag.y, std::sqrt(0.5f) / (1.0f + std::sqrt(0.5f)), 1e-6f);
}

TEST(Paraboloid, DiscTexelsCoverTheHemisphereSolidAngle) {
    const int R = 128;
    double total = 0;
    for (int iy = 0; iy < R; ++iy)
        for (int ix = 0; ix < R; ++ix)
            if (paraboloid::texelInDisc(ix, iy, R)) total += paraboloid::texelSolidAngle(ix, iy, R);
    // The disc's staircase boundary at R = 128 misses or adds under 1% of the area.
    EXPECT_NEAR(total, 2.0 * kPi, 0.01 * 2.0 * kPi);
}

}  // namespace
}  // namespace viscache
