#include "viscache/cache/texel.h"

#include <gtest/gtest.h>

#include <cmath>

#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

TEST(Texel, DistanceValueMatchesImathForEveryHalf) {
    // Imath's table-driven conversion is the reference for all 65536 bit patterns.
    for (uint32_t bits = 0; bits <= 0xffff; ++bits) {
        Imath::half h;
        h.setBits(uint16_t(bits));
        const float expected = float(h), got = distanceValue(h);
        if (std::isnan(expected))
            EXPECT_TRUE(std::isnan(got)) << "bits " << bits;
        else
            EXPECT_EQ(expected, got) << "bits " << bits;
    }
}

TEST(Texel, OctahedralNormalsRoundTrip) {
    // 16-bit octahedral coordinates resolve directions to about 1e-4 radians.
    Rng rng(5);
    for (int i = 0; i < 100000; ++i) {
        const Vec3 n = sampleUniformSphere(rng.next2D());
        uint16_t code[2];
        encodeOctahedral(n, code);
        const Vec3 unit = decodeOctahedral(code);
        EXPECT_NEAR(length(unit), 1.0f, 1e-6f);
        EXPECT_GT(dot(unit, n), std::cos(1e-3f)) << n.x << " " << n.y << " " << n.z;
        // The unnormalised decoding points the same way.
        EXPECT_GT(dot(normalize(decodeOctahedralDirection(code)), unit), 1.0f - 1e-6f);
    }
}

}  // namespace
}  // namespace viscache
