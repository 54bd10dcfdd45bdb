// MIP maps and filtered image lookups against what averaging an image must give.
#include "viscache/scene/mip_map.h"

#include <gtest/gtest.h>

#include "viscache/util/rng.h"

namespace viscache {
namespace {

std::shared_ptr<const Image> randomImage(int w, int h, uint64_t seed) {
    auto image = std::make_shared<Image>();
    image->width = w;
    image->height = h;
    Rng rng(seed);
    for (int i = 0; i < w * h; ++i)
        image->pixels.push_back(Color(rng.nextFloat(), rng.nextFloat(), 2 * rng.nextFloat()));
    return image;
}

Color meanOf(const Image& image) {
    Color sum;
    for (const Color& c : image.pixels) sum += c;
    return sum / float(image.pixels.size());
}

/// Texels alternating 0 and 1 like a chessboard: mean 1/2, and any footprint wider than a few
/// texels must average to about that.
std::shared_ptr<const Image> checker(int size) {
    auto image = std::make_shared<Image>();
    image->width = image->height = size;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) image->pixels.push_back(Color(float((x + y) & 1)));
    return image;
}

TEST(MipMap, EveryLevelKeepsTheImagesMean) {
    // Odd and non-square sizes too: the area weights must not favour any texel.
    for (auto [w, h] : {std::pair{64, 64}, std::pair{37, 20}, std::pair{1, 9}, std::pair{128, 3}}) {
        const auto image = randomImage(w, h, uint64_t(w * 131 + h));
        const MipMap mip(image);
        const Color mean = meanOf(*image);
        EXPECT_EQ(mip.level(mip.levels() - 1).pixels.size(), 1u) << w << "x" << h;
        for (int i = 1; i < mip.levels(); ++i) {
            const Image& level = mip.level(i);
            EXPECT_EQ(level.width, std::max(1, mip.level(i - 1).width / 2));
            const Color m = meanOf(level);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(m[k], mean[k], 1e-5f * std::max(1.0f, mean[k]))
                    << w << "x" << h << " level " << i;
        }
    }
}

TEST(MipMap, AZeroFootprintIsTheBilinearLookup) {
    const auto image = randomImage(16, 8, 3);
    const MipMap mip(image);
    Rng rng(4);
    for (int k = 0; k < 200; ++k) {
        const Vec2 st(rng.nextFloat() * 3 - 1, rng.nextFloat() * 3 - 1);
        for (bool trilinear : {false, true}) {
            const Color a = mip.lookup(st, {0, 0}, {0, 0}, WrapMode::Repeat, {trilinear, 8});
            const Color b = bilinearLookup(*image, st, WrapMode::Repeat);
            for (int c = 0; c < 3; ++c) ASSERT_EQ(a[c], b[c]);
        }
    }
}

TEST(MipMap, WideFootprintsAverageTheChecker) {
    // A footprint of 8 texels and more on a texel checker: both filters give its mean, where
    // a point lookup gives 0 or 1.
    const int size = 256;
    const MipMap mip(checker(size));
    Rng rng(5);
    for (int k = 0; k < 100; ++k) {
        const Vec2 st = rng.next2D();
        const float width = (8.0f + 56.0f * rng.nextFloat()) / size;
        const Color tri = mip.lookup(st, {width, 0}, {0, width}, WrapMode::Repeat, {true, 8});
        EXPECT_NEAR(tri.r, 0.5f, 0.02f);
        // EWA with an anisotropic, rotated footprint.
        const float angle = 6.2831853f * rng.nextFloat();
        const Vec2 major(std::cos(angle) * 3 * width, std::sin(angle) * 3 * width);
        const Vec2 minor(-std::sin(angle) * width, std::cos(angle) * width);
        const Color ewa = mip.lookup(st, major, minor, WrapMode::Repeat, {false, 8});
        EXPECT_NEAR(ewa.r, 0.5f, 0.05f);
    }
}

TEST(MipMap, EwaWeightsTheFootprintsEllipse) {
    // Left half black, right half white: a footprint stretched along the boundary stays near
    // the value of its side, one stretched across it averages both sides.
    const int size = 128;
    auto image = std::make_shared<Image>();
    image->width = image->height = size;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) image->pixels.push_back(Color(x < size / 2 ? 0.0f : 1.0f));
    const MipMap mip(image);
    const float thin = 1.0f / size, long_ = 16.0f / size;
    const Vec2 rightOfEdge(0.5f + 4.0f / size, 0.5f);
    const Color along =
        mip.lookup(rightOfEdge, {0, long_}, {thin, 0}, WrapMode::Clamp, {false, 16});
    const Color across =
        mip.lookup(rightOfEdge, {long_, 0}, {0, thin}, WrapMode::Clamp, {false, 16});
    EXPECT_GT(along.r, 0.95f);
    EXPECT_LT(across.r, 0.85f);
    EXPECT_GT(across.r, 0.4f);
}

TEST(MipMap, MaxAnisotropyCoarsensTheLevel) {
    // A needle-thin footprint would choose the finest level; capped at anisotropy 1 its short
    // axis grows to the long one, and the checker averages out.
    const int size = 256;
    const MipMap mip(checker(size));
    const Vec2 st(0.3f, 0.6f);
    const Color capped =
        mip.lookup(st, {32.0f / size, 0}, {0, 0.01f / size}, WrapMode::Repeat, {false, 1});
    EXPECT_NEAR(capped.r, 0.5f, 0.03f);
}

}  // namespace
}  // namespace viscache
