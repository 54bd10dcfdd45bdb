// The film's two ways of using a pixel filter, against what the filter's integrals predict.
#include "viscache/render/film.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <tuple>
#include <vector>

#include "viscache/util/rng.h"

namespace viscache {
namespace {

/// `passes` passes over a width x height film: each pixel draws its sample point from its
/// own stream and adds value(raster position, u).
void fill(Film& film, int passes, const std::function<Color(Vec2, Rng&)>& value) {
    for (int pass = 0; pass < passes; ++pass) {
        for (int y = 0; y < film.height(); ++y)
            for (int x = 0; x < film.width(); ++x) {
                Rng rng(hashSeed(7, uint64_t(y) * film.width() + x, pass));
                const Film::SamplePoint p = film.samplePoint(x, y, rng.next2D());
                film.addSample(x, y, p, value(p.raster, rng));
            }
        film.finishPass();
    }
}

/// Variance over the pixels at least `border` from the edges of their red channel.
double pixelVariance(const Film& film, int border) {
    double sum = 0, sum2 = 0, n = 0;
    for (int y = border; y < film.height() - border; ++y)
        for (int x = border; x < film.width() - border; ++x) {
            const double v = film.pixel(x, y).r;
            sum += v;
            sum2 += v * v;
            n += 1;
        }
    return sum2 / n - sqr(sum / n);
}

PixelFilter tent() {
    PixelFilterDesc d = defaultFilter(FilterType::kTriangle);
    d.radius = Vec2(1.0f, 1.0f);  // the Bitterli scenes' filter
    return PixelFilter(d);
}

TEST(Film, SplattingAveragesAsManySamplesAsTheFilterPredicts) {
    // Independent sample values of variance s^2: a pixel that draws its own N samples from
    // the filter has variance s^2 / N. Splatted, it averages every sample its filter reaches
    // with weights f: variance s^2 (int f^2) / (N (int f)^2), which for the tent of radius 1
    // is (2/3)^2 / 1 = 4/9 of that.
    const int size = 96, passes = 64;
    auto noise = [](Vec2, Rng& rng) { return Color(rng.nextFloat()); };
    Film splat(size, size, tent(), FilterSampling::kSplat);
    Film importance(size, size, tent(), FilterSampling::kImportance);
    fill(splat, passes, noise);
    fill(importance, passes, noise);
    const double expectedImportance = (1.0 / 12.0) / passes;  // uniform [0, 1): s^2 = 1/12
    EXPECT_NEAR(pixelVariance(importance, 2) / expectedImportance, 1.0, 0.08);
    EXPECT_NEAR(pixelVariance(splat, 2) / pixelVariance(importance, 2), 4.0 / 9.0, 0.05);
}

TEST(Film, BothSamplingsConvergeToTheFilteredImage) {
    // A smooth image, linear in x and y: a symmetric filter's weighted mean of it is its value
    // at the pixel's centre, whichever way the samples reach the pixel.
    const int size = 12, passes = 2000;
    auto ramp = [](Vec2 p, Rng&) { return Color(1.0f + 0.25f * p.x + 0.5f * p.y); };
    for (FilterSampling sampling : {FilterSampling::kSplat, FilterSampling::kImportance}) {
        for (FilterType type :
             {FilterType::kTriangle, FilterType::kGaussian, FilterType::kMitchell}) {
            Film film(size, size, PixelFilter(defaultFilter(type)), sampling);
            fill(film, passes, ramp);
            // Away from the edges, where the splatted filter is whole.
            for (int y = 3; y < size - 3; ++y)
                for (int x = 3; x < size - 3; ++x) {
                    const double expected = 1.0 + 0.25 * (x + 0.5) + 0.5 * (y + 0.5);
                    ASSERT_NEAR(film.pixel(x, y).r, expected, 0.01 * expected)
                        << toString(type) << " " << toString(sampling) << " " << x << "," << y;
                }
        }
    }
}

TEST(Film, ASplattedSampleReachesOnlyPixelsWithinTheFilter) {
    // One lit sample per pass, in pixel (5, 5), all others black: the tent of radius 1 lets
    // it into the 3x3 pixels around it and no further.
    const int size = 11;
    Film film(size, size, tent(), FilterSampling::kSplat);
    fill(film, 16,
         [](Vec2 p, Rng&) { return Color(int(p.x) == 5 && int(p.y) == 5 ? 1.0f : 0.0f); });
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool near = std::abs(x - 5) <= 1 && std::abs(y - 5) <= 1;
            if (near)
                EXPECT_GT(film.pixel(x, y).r, 0.0f) << x << "," << y;
            else
                EXPECT_EQ(film.pixel(x, y).r, 0.0f) << x << "," << y;
        }
    EXPECT_EQ(film.samplesPerPixel(), 16u);
}

// One pass splatted against the definition, each pixel's filter-weighted mean of the samples
// it reaches, summed here from PixelFilter::evaluate: for the scenes' tent, whose weights
// the film works out once per sample and row or column, and for a Gaussian so wide (and a
// film so wide) that the film evaluates it per pixel and sample instead.
TEST(Film, ASplattedPassIsEachPixelsFilterWeightedMean) {
    PixelFilterDesc wide = defaultFilter(FilterType::kGaussian);
    wide.radius = Vec2(100.0f, 3.0f);  // a band's tables: 22 rows x 1000 x 208 > 2^22 floats
    for (const auto& [filter, width, height] :
         {std::tuple{tent(), 37, 29}, std::tuple{PixelFilter(wide), 1000, 12}}) {
        Film film(width, height, filter, FilterSampling::kSplat);
        std::vector<Film::SamplePoint> points;
        std::vector<Color> values;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                Rng rng(hashSeed(5, uint64_t(y) * width + x, 0));
                points.push_back(film.samplePoint(x, y, rng.next2D()));
                values.push_back(Color(rng.nextFloat(), 1.0f, 0.5f));
                film.addSample(x, y, points.back(), values.back());
            }
        film.finishPass();
        const int reachX = int(std::ceil(filter.desc().radius.x - 0.5f));
        const int reachY = int(std::ceil(filter.desc().radius.y - 0.5f));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                double sum = 0, weight = 0;
                for (int qy = std::max(0, y - reachY); qy <= std::min(height - 1, y + reachY); ++qy)
                    for (int qx = std::max(0, x - reachX); qx <= std::min(width - 1, x + reachX);
                         ++qx) {
                        const size_t q = size_t(qy) * width + qx;
                        const double w = filter.evaluate(points[q].raster -
                                                         Vec2(float(x) + 0.5f, float(y) + 0.5f));
                        sum += w * values[q].r;
                        weight += w;
                    }
                ASSERT_GT(weight, 0.0);
                ASSERT_NEAR(film.pixel(x, y).r, sum / weight, 1e-5 * sum / weight)
                    << width << "x" << height << " at " << x << "," << y;
            }
    }
}

}  // namespace
}  // namespace viscache

namespace viscache {
namespace {

/// Passes `first`, first + stride, ... below `end` of a film of values spanning twelve
/// orders of magnitude, splatted through a wide filter.
void passesInto(Film& film, int first, int stride, int end) {
    for (int pass = first; pass < end; pass += stride) {
        for (int y = 0; y < film.height(); ++y)
            for (int x = 0; x < film.width(); ++x) {
                Rng rng(hashSeed(3, uint64_t(y) * film.width() + x, pass));
                const Film::SamplePoint p = film.samplePoint(x, y, rng.next2D());
                const float scale = std::pow(10.0f, float(int(rng.nextFloat() * 12.0f)) - 6.0f);
                film.addSample(x, y, p, Color(rng.nextFloat(), rng.nextFloat(), 1.0f) * scale);
            }
        film.finishPass();
    }
}

TEST(Film, FilmsOfInterleavedPassesAddUpToOneFilmBitForBit) {
    const PixelFilter filter(defaultFilter(FilterType::kGaussian));
    Film all(9, 7, filter), even(9, 7, filter), odd(9, 7, filter),
        thirds[3] = {Film(9, 7, filter), Film(9, 7, filter), Film(9, 7, filter)};
    passesInto(all, 0, 1, 11);
    passesInto(even, 0, 2, 11);
    passesInto(odd, 1, 2, 11);
    for (int r = 0; r < 3; ++r) passesInto(thirds[r], r, 3, 11);
    odd.add(even);  // in either order
    thirds[2].add(thirds[0]);
    thirds[2].add(thirds[1]);
    EXPECT_EQ(odd.samplesPerPixel(), 11u);
    // The sums themselves, not only the float pixels (which would hide a last-bit difference
    // of double sums added in another order).
    for (size_t i = 0; i < 3 * all.pixelCount(); ++i) {
        EXPECT_TRUE(odd.colourSums()[i] == all.colourSums()[i]) << i;
        EXPECT_TRUE(thirds[2].colourSums()[i] == all.colourSums()[i]) << i;
    }
    for (size_t i = 0; i < all.pixelCount(); ++i)
        EXPECT_TRUE(odd.weightSums()[i] == all.weightSums()[i]);
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 9; ++x)
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(odd.pixel(x, y)[c], all.pixel(x, y)[c]);
                EXPECT_EQ(thirds[2].pixel(x, y)[c], all.pixel(x, y)[c]);
            }
    EXPECT_THROW(all.add(Film(8, 7, filter)), Error);
}

}  // namespace
}  // namespace viscache
