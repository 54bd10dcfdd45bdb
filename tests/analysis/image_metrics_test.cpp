#include "viscache/analysis/image_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "viscache/util/error.h"

namespace viscache {
namespace {

Image constant(int w, int h, Color c) {
    Image im;
    im.width = w;
    im.height = h;
    im.pixels.assign(size_t(w) * h, c);
    return im;
}

TEST(ImageMetrics, IdenticalImagesHaveZeroError) {
    Image a = constant(4, 3, Color(0.2f, 0.5f, 3.0f));
    ImageErrors e = compareImages(a, a);
    EXPECT_EQ(e.relMse, 0.0);
    EXPECT_EQ(e.rmse, 0.0);
}

TEST(ImageMetrics, RelMseFollowsItsDefinition) {
    // (1.1 - 1)^2 / (1 + 0.01) in every channel and pixel.
    ImageErrors e = compareImages(constant(2, 2, Color(1.1f)), constant(2, 2, Color(1.0f)));
    EXPECT_NEAR(e.relMse, 0.01 / 1.01, 1e-6);
    EXPECT_NEAR(e.rmse, 0.1, 1e-6);
    EXPECT_NEAR(e.meanImage.g, 1.1f, 1e-6f);
}

TEST(ImageMetrics, ClampingLimitsBothImages) {
    ImageErrors e = compareImages(constant(1, 1, Color(5.0f)), constant(1, 1, Color(2.0f)), 1.0f);
    EXPECT_EQ(e.relMse, 0.0);
}

TEST(ImageMetrics, LargerImageIsBoxFilteredDown) {
    Image big = constant(4, 4, Color(0.0f));
    big.at(0, 0) = Color(4.0f);  // the top-left 2x2 block averages to 1
    Image small = constant(2, 2, Color(0.0f));
    small.at(0, 0) = Color(1.0f);
    EXPECT_NEAR(compareImages(big, small).rmse, 0.0, 1e-7);
    EXPECT_NEAR(compareImages(small, big).rmse, 0.0, 1e-7);
}

TEST(ImageMetrics, SizesWithoutACommonFactorAreAnError) {
    EXPECT_THROW(compareImages(constant(3, 3, Color()), constant(2, 2, Color())), Error);
    EXPECT_THROW(compareImages(constant(4, 2, Color()), constant(2, 2, Color())), Error);
}

TEST(ImageMetrics, NonFinitePixelsAreCounted) {
    Image a = constant(2, 1, Color(1.0f));
    a.at(1, 0) = Color(NAN, 0, 0);
    EXPECT_EQ(compareImages(a, constant(2, 1, Color(1.0f))).nonFinite, 1);
}

TEST(ImageMetrics, BlockMeansKeepBiasAndAverageNoiseAway) {
    // Alternating +-0.5 around the reference is pure noise: it cancels in 2x2 means. A
    // constant offset of 0.1 is bias: it stays. The ragged last column and row are cut off
    // (a 5x3 image holds two whole 2x2 blocks), so their large error does not count.
    Image reference = constant(5, 3, Color(1.0f));
    Image noisy = reference, biased = reference;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            noisy.at(x, y) = Color((x + y) % 2 ? 1.5f : 0.5f);
            biased.at(x, y) = Color(1.1f);
        }
    noisy.at(4, 0) = noisy.at(0, 2) = Color(100.0f);
    EXPECT_GT(compareImages(noisy, reference).relMse, 0.2);
    EXPECT_NEAR(compareBlockMeans(noisy, reference, 2).relMse, 0.0, 1e-12);
    EXPECT_NEAR(compareBlockMeans(biased, reference, 2).relMse, 0.01 / 1.01, 1e-6);
    EXPECT_EQ(cropToMultiple(reference, 2).width, 4);
    EXPECT_EQ(cropToMultiple(reference, 2).height, 2);
    EXPECT_THROW(compareBlockMeans(noisy, reference, 4), Error);  // not one whole block
    EXPECT_THROW(compareBlockMeans(noisy, constant(4, 2, Color()), 2), Error);
}

}  // namespace
}  // namespace viscache
