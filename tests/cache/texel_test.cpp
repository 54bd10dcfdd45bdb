#include "viscache/cache/texel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "support/highway_targets.h"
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

// encodeTexels (the map renderer's lanes) must store what Imath's rounding and
// encodeOctahedral store, on every SIMD target: distances over the whole non-negative float
// range (a sweep of bit patterns, the halves' rounding ties, their edges and +inf) and unit
// normals in every octant, in chunks whose sizes leave tails of every length.
TEST(Texel, EncodeTexelsGivesTheScalarConversionsBits) {
    std::vector<float> distances;
    for (uint64_t bits = 0; bits <= 0x7f800000u; bits += 997) {
        float f;
        const uint32_t b = uint32_t(bits);
        std::memcpy(&f, &b, sizeof f);
        distances.push_back(f);
    }
    for (int e = -26; e <= 16; ++e)  // each binade's ties and neighbours
        for (float m : {1.0f, 1.0f + 0x1p-11f, 1.0f + 3 * 0x1p-11f, 1.5f + 0x1p-11f, 2.5f, 1.75f})
            for (float f = std::ldexp(m, e), k = 0; k < 3; ++k, f = std::nextafter(f, 1e9f))
                distances.push_back(f);
    for (float f : {0.0f, 0x1p-24f, 0x1p-25f, 3 * 0x1p-25f, 0x1p-14f, 65504.0f, 65519.996f,
                    65520.0f, 65536.0f, 1e30f, kInfinity})
        distances.push_back(f);
    std::vector<float> nx, ny, nz;
    Rng rng(11);
    for (size_t i = 0; i < distances.size(); ++i) {
        Vec3 n = sampleUniformSphere(rng.next2D());
        if (i % 7 == 0) n = Vec3(i % 2 ? -0.0f : 0.0f, i % 3 ? 1.0f : -1.0f, 0.0f);  // on the rim
        if (i % 11 == 0) n = Vec3(0.0f, 0.0f, i % 2 ? 1.0f : -1.0f);
        nx.push_back(n.x);
        ny.push_back(n.y);
        nz.push_back(n.z);
    }
    const size_t count = distances.size();
    test::onEveryTarget([&] {
        std::vector<uint16_t> h(count), n0(count), n1(count);
        for (size_t begin = 0, chunk = 1; begin < count; begin += chunk, chunk = chunk % 61 + 1) {
            const size_t m = std::min(chunk, count - begin);
            encodeTexels(&distances[begin], &nx[begin], &ny[begin], &nz[begin], m, &h[begin],
                         &n0[begin], &n1[begin]);
        }
        size_t wrong = 0;
        for (size_t i = 0; i < count && wrong < 10; ++i) {
            uint16_t code[2];
            encodeOctahedral(Vec3(nx[i], ny[i], nz[i]), code);
            const uint16_t half = Imath::half(distances[i]).bits();
            if (h[i] != half || n0[i] != code[0] || n1[i] != code[1]) {
                ++wrong;
                ADD_FAILURE() << "distance " << distances[i] << ": " << h[i] << " not " << half
                              << "; normal (" << nx[i] << ", " << ny[i] << ", " << nz[i]
                              << "): " << n0[i] << ", " << n1[i] << " not " << code[0] << ", "
                              << code[1];
            }
        }
        // Distances alone, as instant radiosity's shadow maps ask.
        std::vector<uint16_t> alone(count);
        encodeTexels(distances.data(), nullptr, nullptr, nullptr, count, alone.data(), nullptr,
                     nullptr);
        EXPECT_EQ(alone, h);
    });
}

}  // namespace
}  // namespace viscache
