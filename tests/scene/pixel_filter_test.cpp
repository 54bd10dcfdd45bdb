#include "viscache/scene/pixel_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/film_helpers.h"
#include "support/scene_factories.h"
#include "viscache/render/film.h"
#include "viscache/render/path_tracer.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

const FilterType kAllTypes[] = {FilterType::kBox, FilterType::kTriangle, FilterType::kGaussian,
                                FilterType::kMitchell, FilterType::kSinc};

/// Midpoint-rule integral of f over the cell [x0, x1] x [y0, y1].
double integrate(const PixelFilter& f, float x0, float x1, float y0, float y1, int steps = 64) {
    double sum = 0.0;
    const double hx = (x1 - x0) / steps, hy = (y1 - y0) / steps;
    for (int j = 0; j < steps; ++j)
        for (int i = 0; i < steps; ++i)
            sum += f.evaluate(Vec2(float(x0 + (i + 0.5) * hx), float(y0 + (j + 0.5) * hy)));
    return sum * hx * hy;
}

TEST(PixelFilter, ValuesAreThoseOfPbrtV3) {
    // Integrals with closed forms: a box of radius r covers (2r)^2; a tent of radius r has
    // area r^2 per axis.
    PixelFilter box(defaultFilter(FilterType::kBox));
    EXPECT_NEAR(integrate(box, -0.5f, 0.5f, -0.5f, 0.5f), 1.0, 1e-6);
    PixelFilter tent(defaultFilter(FilterType::kTriangle));
    EXPECT_NEAR(integrate(tent, -2, 2, -2, 2, 256), 16.0, 1e-3);
    // Mitchell-Netravali with B = C = 1/3 is 8/9 per axis at its centre (pbrt-v3's
    // Mitchell1D(0) is (6 - 2B) / 6). Its cubic integrates to 1 over [-2, 2]; pbrt-v3
    // stretches that onto [-r, r] (x -> 2x / r), so each axis integrates to r / 2.
    PixelFilter mitchell(defaultFilter(FilterType::kMitchell));
    EXPECT_NEAR(mitchell.evaluate(Vec2(0, 0)), std::pow((6.0 - 2.0 / 3.0) / 6.0, 2), 1e-6);
    EXPECT_NEAR(integrate(mitchell, -2, 2, -2, 2, 512), 1.0, 1e-4);
    // The Lanczos sinc is 1 at its centre and 0 at every integer offset.
    PixelFilter sinc(defaultFilter(FilterType::kSinc));
    EXPECT_NEAR(sinc.evaluate(Vec2(0, 0)), 1.0f, 1e-6f);
    EXPECT_NEAR(sinc.evaluate(Vec2(1, 0)), 0.0f, 1e-6f);
    EXPECT_NEAR(sinc.evaluate(Vec2(0, 3)), 0.0f, 1e-6f);
    // The Gaussian reaches 0 at its radius.
    PixelFilter gauss(defaultFilter(FilterType::kGaussian));
    EXPECT_NEAR(gauss.evaluate(Vec2(2, 0)), 0.0f, 1e-7f);
    EXPECT_GT(gauss.evaluate(Vec2(0, 0)), gauss.evaluate(Vec2(0.5f, 0.5f)));
    for (FilterType t : kAllTypes) {
        const PixelFilter f(defaultFilter(t));
        const Vec2 r = f.desc().radius;
        EXPECT_EQ(f.evaluate(Vec2(r.x * 1.01f, 0)), 0.0f) << toString(t);
    }
}

TEST(PixelFilter, SamplesAreDistributedAsTheFilter) {
    // Importance sampling: the weighted share of samples in each of 8 x 8 cells of the
    // filter's square is the cell's share of the filter's integral (weights +-1 divided by
    // their sum, as the film divides). Binomial noise: N = 400k samples.
    for (FilterType t : kAllTypes) {
        const PixelFilter f(defaultFilter(t));
        const Vec2 r = f.desc().radius;
        constexpr int kCells = 8;
        const int n = 400000;
        std::vector<double> share(kCells * kCells, 0.0);
        double weights = 0.0;
        Rng rng(7);
        for (int k = 0; k < n; ++k) {
            const PixelFilter::Sample s = f.sample(rng.next2D());
            ASSERT_LE(std::abs(s.offset.x), r.x) << toString(t);
            ASSERT_LE(std::abs(s.offset.y), r.y) << toString(t);
            ASSERT_TRUE(s.weight == 1.0f || s.weight == -1.0f) << toString(t);
            const int i = std::min(kCells - 1, int((s.offset.x + r.x) / (2 * r.x) * kCells));
            const int j = std::min(kCells - 1, int((s.offset.y + r.y) / (2 * r.y) * kCells));
            share[size_t(j * kCells + i)] += s.weight;
            weights += s.weight;
        }
        const double total = integrate(f, -r.x, r.x, -r.y, r.y, 512);
        for (int j = 0; j < kCells; ++j)
            for (int i = 0; i < kCells; ++i) {
                const float x0 = -r.x + 2 * r.x * i / kCells, y0 = -r.y + 2 * r.y * j / kCells;
                const double expected =
                    integrate(f, x0, x0 + 2 * r.x / kCells, y0, y0 + 2 * r.y / kCells) / total;
                const double got = share[size_t(j * kCells + i)] / weights;
                // 5 binomial standard errors of a share near |expected|, and the tabulated
                // filters' piecewise-constant cells.
                const double sigma = std::sqrt(std::max(std::abs(expected), 1e-4) / n);
                EXPECT_NEAR(got, expected, 5 * sigma + 2e-4)
                    << toString(t) << " cell " << i << "," << j;
            }
    }
}

TEST(PixelFilter, AHugeWidthInAFileCostsABoundedTable) {
    // A width no one would render with (a fuzzer's): the table stays small, the samples
    // finite and inside the radius.
    PixelFilterDesc d = defaultFilter(FilterType::kMitchell);
    d.radius = Vec2(1e30f, 3.0f);
    const PixelFilter f(d);
    Rng rng(1);
    for (int k = 0; k < 1000; ++k) {
        const PixelFilter::Sample s = f.sample(rng.next2D());
        ASSERT_TRUE(std::isfinite(s.offset.x) && std::isfinite(s.offset.y));
        ASSERT_LE(std::abs(s.offset.x), 1e30f);
        ASSERT_LE(std::abs(s.offset.y), 3.0f);
    }
}

TEST(PixelFilter, TheDefaultBoxPlacesSamplesAsPlainJitter) {
    // Without a PixelFilter a sample of pixel (x, y) lies at (x, y) + u, as it did before
    // filters existed: images rendered without one are unchanged bit for bit.
    for (FilterSampling sampling : {FilterSampling::kSplat, FilterSampling::kImportance}) {
        Film film(64, 64, PixelFilter(), sampling);
        Rng rng(3);
        for (int k = 0; k < 10000; ++k) {
            const int x = int(rng.nextUint() % 64), y = int(rng.nextUint() % 64);
            const Vec2 u = rng.next2D();
            const Film::SamplePoint p = film.samplePoint(x, y, u);
            ASSERT_EQ(p.raster.x, float(x) + u.x);
            ASSERT_EQ(p.raster.y, float(y) + u.y);
            ASSERT_EQ(p.weight, 1.0f);
        }
    }
}

TEST(PixelFilter, AWhiteFurnaceStaysWhiteWithEveryFilter) {
    // Every ray inside the closed emitting box sees the same radiance Le (1 + a + ... + a^D),
    // so every pixel's weighted mean is that value whatever the filter, negative lobes too.
    const float albedo = 0.5f, Le = 1.0f;
    Scene scene = test::makeFurnaceBox(albedo, Le);
    EmbreeScene accel(scene);
    const int size = 8;
    PerspectiveCamera camera(scene.camera, size, size);
    PathTracerSettings settings;
    settings.maxDepth = 1;
    PathTracer pt(accel, camera, settings);
    const double expected = Le * (1.0 + albedo);
    for (FilterSampling sampling : {FilterSampling::kSplat, FilterSampling::kImportance})
        for (FilterType t : kAllTypes) {
            const Film film = test::renderPasses(pt, size, size, 64, 5,
                                                 PixelFilter(defaultFilter(t)), sampling);
            const Color mean = test::meanOf(film);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(mean[k], expected, 0.03 * expected)
                    << toString(t) << " " << toString(sampling);
        }
}

TEST(PixelFilter, ScenesNameTheirFilter) {
    auto load = [](const std::string& directive) {
        return loadPbrtString(directive + "\nWorldBegin\nWorldEnd\n", "t.pbrt");
    };
    const Scene box = load("");
    EXPECT_EQ(box.filter.type, FilterType::kBox);
    EXPECT_EQ(box.filter.radius.x, 0.5f);
    const Scene tent = load("PixelFilter \"triangle\" \"float xwidth\" 1 \"float ywidth\" 1");
    EXPECT_EQ(tent.filter.type, FilterType::kTriangle);
    EXPECT_EQ(tent.filter.radius.x, 1.0f);
    EXPECT_EQ(tent.filter.radius.y, 1.0f);
    const Scene mitchell = load("PixelFilter \"mitchell\" \"float B\" 0.5");
    EXPECT_EQ(mitchell.filter.radius.x, 2.0f);
    EXPECT_EQ(mitchell.filter.b, 0.5f);
    EXPECT_NEAR(mitchell.filter.c, 1.0f / 3.0f, 1e-7f);
    try {
        load("PixelFilter \"blackman\"");
        FAIL() << "an unknown filter was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("t.pbrt:1:1: unknown PixelFilter \"blackman\""),
                  std::string::npos)
            << e.what();
    }
    try {
        load("PixelFilter \"gaussian\" \"float xwidth\" -1");
        FAIL() << "a negative width was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("t.pbrt:1:1: gaussian filter: its xwidth must be "
                                             "positive"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace viscache
