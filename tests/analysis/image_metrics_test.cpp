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

}  // namespace
}  // namespace viscache
