// The infinite (environment) light: mapping, importance sampling, integrals, and its files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "support/params.h"
#include "support/scenes.h"
#include "support/temp_files.h"
#include "viscache/scene/image.h"
#include "viscache/scene/light_factory.h"
#include "viscache/scene/lights/infinite_light.h"
#include "viscache/util/log.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

using test::numberParam;
using test::makeImage;
using test::stringParam;

/// A smooth sky-like gradient with a small bright "sun" and a black band: high dynamic range
/// and zeros, the cases importance sampling must get right.
Image testMap() {
    return makeImage(32, 16, [](int x, int y) {
        if (y == 11) return Color(0.0f);
        float sky = 1.0f + 0.5f * std::cos(2 * kPi * x / 32.0f) + 0.1f * float(y);
        Color c(sky, 0.8f * sky, 0.5f);
        if (x == 5 && y == 4) c = c + Color(400.0f, 300.0f, 200.0f);
        return c;
    });
}

/// The analytic integral of the map as pbrt defines it: sum of pixel * solid angle of pixel.
Color pixelIntegral(const Image& img) {
    Color sum;
    for (int y = 0; y < img.height; ++y) {
        float omega = 2 * kPi / img.width *
                      (std::cos(kPi * y / img.height) - std::cos(kPi * (y + 1) / img.height));
        for (int x = 0; x < img.width; ++x) sum += img.at(x, y) * omega;
    }
    return sum;
}

/// Deterministic fine quadrature of the bilinear Le over the sphere (midpoint rule in
/// (phi, cos theta), 16 x 16 points per pixel).
double quadratureOfLe(const InfiniteLight& light, int w, int h) {
    const int nu = 16 * w, nz = 16 * h;
    double sum = 0;
    for (int j = 0; j < nz; ++j) {
        float z = 1 - 2 * (j + 0.5f) / nz;
        float r = safeSqrt(1 - z * z);
        for (int i = 0; i < nu; ++i) {
            float phi = 2 * kPi * (i + 0.5f) / nu;
            sum += light.Le(Vec3(r * std::cos(phi), r * std::sin(phi), z)).g;
        }
    }
    return sum * 4 * kPi / (double(nu) * nz);
}

struct Estimate {
    double mean = 0, stderr_ = 0;
};

template <typename F>
Estimate monteCarlo(int n, uint64_t seed, F&& sample) {
    Rng rng(seed);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        double v = sample(rng.next2D());
        sum += v;
        sum2 += v * v;
    }
    Estimate e;
    e.mean = sum / n;
    e.stderr_ = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
    return e;
}

TEST(LightInfinite, TopImageRowIsLightSpacePlusZ) {
    Image img = makeImage(8, 4, [](int x, int y) { return Color(y == 0 ? 10.0f : 1.0f + x); });
    InfiniteLight light(Transform(), img, Color(1.0f));
    EXPECT_FLOAT_EQ(light.Le(Vec3(0, 0, 1)).g, 10.0f);
    EXPECT_FLOAT_EQ(light.Le(Vec3(0, 0, -1)).r, light.lookup(Vec2(0.0f, 0.999f)).r);
    EXPECT_LT(light.Le(Vec3(0, 0, -1)).g, 10.0f);
    // Pixel centres return the pixels: column x is at phi = 2 pi (x + 0.5) / width.
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            Vec3 w = InfiniteLight::uvToDirection(Vec2((x + 0.5f) / 8, (y + 0.5f) / 4));
            EXPECT_NEAR(light.Le(w).g, img.at(x, y).g, 1e-4f) << x << "," << y;
        }
    Vec2 st = InfiniteLight::directionToUv(Vec3(0, 1, 0));
    EXPECT_NEAR(st.x, 0.25f, 1e-6f);
    EXPECT_NEAR(st.y, 0.5f, 1e-6f);
    st = InfiniteLight::directionToUv(Vec3(0, -1, 0));  // phi wraps into [0, 2 pi)
    EXPECT_NEAR(st.x, 0.75f, 1e-6f);

    // Light-to-world rotating +z onto +y: the top row is now seen looking up +y.
    InfiniteLight rotated(Transform::rotate(-90, Vec3(1, 0, 0)), img, Color(2.0f));
    EXPECT_NEAR(rotated.Le(Vec3(0, 1, 0)).g, 20.0f, 1e-4f);
    // Away from the poles (where phi is undefined) Le(R d) = scale * Le(d).
    Vec3 d = normalize(Vec3(1, 2, -0.5f));
    Vec3 rd = Transform::rotate(-90, Vec3(1, 0, 0)).applyVector(d);
    EXPECT_NEAR(rotated.Le(rd).g, 2 * light.Le(d).g, 1e-3f);
}

TEST(LightInfinite, SampleLiPdfMatchesPdfLi) {
    InfiniteLight light(Transform::rotate(30, normalize(Vec3(1, 2, 3))), testMap(), Color(1.0f));
    EXPECT_TRUE(light.isInfinite());
    EXPECT_FALSE(light.isDelta());
    Rng rng(21);
    int n = 20000, agree = 0;
    for (int i = 0; i < n; ++i) {
        auto s = light.sampleLi(Vec3(1, 2, 3), rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_EQ(s->distance, kInfinity);
        ASSERT_GT(s->pdf, 0.0f);
        ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f);
        // lightP and lightN are ignored: garbage must not matter.
        float pdf = light.pdfLi(Vec3(-7, 0, 1), s->wi, Vec3(1e9f, 0, 0), Vec3());
        // A sample on a pixel border may round into the neighbour (another pdf): rare.
        agree += std::abs(pdf - s->pdf) <= 2e-3f * s->pdf ? 1 : 0;
        EXPECT_NEAR(s->Li.g, light.Le(s->wi).g, 2e-2f * (1 + s->Li.g));
    }
    EXPECT_GE(agree, n - n / 200);
}

TEST(LightInfinite, IntegralOfLeAgreesThreeWays) {
    Image img = testMap();
    InfiniteLight light(Transform::rotate(50, Vec3(0, 1, 1)), img, Color(1.0f));
    const int n = 400000;
    Estimate importance = monteCarlo(n, 22, [&](Vec2 u) {
        auto s = light.sampleLi(Vec3(), u);
        return s ? s->Li.g / s->pdf : 0.0;
    });
    Estimate uniform = monteCarlo(n, 23, [&](Vec2 u) {
        return light.Le(sampleUniformSphere(u)).g / uniformSpherePdf();
    });
    double analytic = pixelIntegral(img).g;
    double quadrature = quadratureOfLe(light, img.width, img.height);
    // Bilinear reconstruction and the pixel sum differ slightly (second order in the pixel
    // size, largest at the clamped poles): 1% allowed between them.
    EXPECT_NEAR(quadrature, analytic, 0.01 * analytic);
    // Monte Carlo against the quadrature of the same Le: 5 standard errors.
    EXPECT_NEAR(importance.mean, quadrature, 5 * importance.stderr_ + 1e-3 * quadrature);
    EXPECT_NEAR(uniform.mean, quadrature, 5 * uniform.stderr_ + 1e-3 * quadrature);
    // The point of importance sampling: with a bright sun it is far less noisy.
    EXPECT_LT(importance.stderr_ * 3, uniform.stderr_);
}

TEST(LightInfinite, PdfPositiveWhereverLeIs) {
    // Mostly black with isolated bright pixels: bilinear Le bleeds into black neighbours, so a
    // distribution from the pixels alone would have pdf 0 where Le > 0 (a biased estimator).
    Image img = makeImage(16, 8, [](int x, int y) {
        return (x == 3 && y == 2) || (x == 15 && y == 7) ? Color(5.0f) : Color(0.0f);
    });
    InfiniteLight light(Transform(), img, Color(1.0f));
    Rng rng(24);
    int lit = 0;
    for (int i = 0; i < 50000; ++i) {
        Vec3 w = sampleUniformSphere(rng.next2D());
        if (light.Le(w).g > 0) {
            ++lit;
            EXPECT_GT(light.pdfLi(Vec3(), w, Vec3(), Vec3()), 0.0f);
        }
    }
    EXPECT_GT(lit, 100);
    Estimate importance = monteCarlo(200000, 25, [&](Vec2 u) {
        auto s = light.sampleLi(Vec3(), u);
        return s ? s->Li.g / s->pdf : 0.0;
    });
    double quadrature = quadratureOfLe(light, img.width, img.height);
    EXPECT_NEAR(importance.mean, quadrature, 5 * importance.stderr_ + 1e-3 * quadrature);
}

TEST(LightInfinite, ConstantEnvironmentGivesIrradiancePiL) {
    const float L = 2.0f;
    InfiniteLight constant(Transform::rotate(20, Vec3(1, 0, 0)), Color(L));
    Image flat = makeImage(16, 8, [&](int, int) { return Color(1.0f); });
    InfiniteLight mapped(Transform(), flat, Color(L));
    const Vec3 n = normalize(Vec3(0.3f, -1.0f, 0.2f));
    for (const InfiniteLight* light : {&constant, &mapped}) {
        EXPECT_FLOAT_EQ(light->Le(Vec3(0.6f, 0.0f, 0.8f)).g, L);
        // Cosine-weighted estimate of irradiance on a plane with normal n.
        Estimate e = monteCarlo(200000, 26, [&](Vec2 u) {
            auto s = light->sampleLi(Vec3(), u);
            return s ? s->Li.g * std::max(0.0f, dot(n, s->wi)) / s->pdf : 0.0;
        });
        EXPECT_NEAR(e.mean, kPi * L, 5 * e.stderr_) << (light->hasMap() ? "map" : "constant");
        EXPECT_NEAR(light->averageLuminance(), L, 2e-3f * L);
    }
    EXPECT_FLOAT_EQ(constant.pdfLi(Vec3(), Vec3(0, 0, 1), Vec3(), Vec3()), kInv4Pi);
}

TEST(LightInfinite, PowerIsPiR2TimesAverage) {
    InfiniteLight light(Transform(), Color(3.0f));
    EXPECT_EQ(light.power(), 0.0f);  // the scene size is known only after preprocess
    light.preprocess(Vec3(-1, -2, -2), Vec3(1, 2, 2));  // radius 3
    EXPECT_NEAR(light.power(), kPi * 9 * 3, 1e-3f);
    InfiniteLight dim(Transform(), testMap(), Color(1.0f)), bright(Transform(), testMap(), Color(2.0f));
    dim.preprocess(Vec3(-1, -2, -2), Vec3(1, 2, 2));
    bright.preprocess(Vec3(-1, -2, -2), Vec3(1, 2, 2));
    EXPECT_GT(dim.power(), 0.0f);
    EXPECT_NEAR(bright.power(), 2 * dim.power(), 1e-4f * dim.power());
}

TEST(LightInfiniteFactory, MapFromExrFile) {
    std::string dir = test::freshTempDirForCurrentTest().string();
    Image img = makeImage(16, 8, [](int x, int y) { return Color(y == 0 ? 8.0f : 1.0f, 0.5f, float(x)); });
    test::writeRgbImage(dir + "/sky.exr", img);
    ParamSet ps;
    ps.add(stringParam("string", "mapname", "sky.exr"));
    ps.add(numberParam("rgb", "L", {0.5, 0.5, 0.5}));
    ps.add(numberParam("integer", "samples", {8}));
    LoadContext ctx;
    ctx.directory = dir;
    auto light = makeLight("infinite", ps, Transform(), ctx);
    ASSERT_TRUE(light);
    EXPECT_EQ(light->typeName(), "infinite");
    EXPECT_TRUE(light->isInfinite());
    EXPECT_NEAR(light->Le(Vec3(0, 0, 1)).r, 4.0f, 1e-4f);
    EXPECT_NEAR(light->Le(Vec3(0, 0, -1)).r, 0.5f, 1e-4f);
    for (const Param& p : ps.params()) EXPECT_TRUE(p.used) << p.name << " was not read";
}

TEST(LightInfiniteFactory, HandWrittenPfmKeepsTopRowAtPlusZ) {
    // PFM stores rows bottom to top; written here byte by byte so the check does not rely on
    // the library that reads it. The top row (written last) is bright.
    std::string path = (test::freshTempDirForCurrentTest() / "rows.pfm").string();
    const int w = 4, h = 3;
    {
        std::ofstream f(path, std::ios::binary);
        f << "PF\n" << w << " " << h << "\n-1.0\n";  // negative scale: little-endian
        for (int fileRow = 0; fileRow < h; ++fileRow) {
            float v = fileRow == h - 1 ? 9.0f : 1.0f;
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) f.write(reinterpret_cast<const char*>(&v), 4);
        }
    }
    ParamSet ps;
    ps.add(stringParam("string", "mapname", path));
    auto light = makeLight("infinite", ps, Transform(), LoadContext{});
    ASSERT_TRUE(light);
    EXPECT_NEAR(light->Le(Vec3(0, 0, 1)).g, 9.0f, 1e-4f);
    EXPECT_NEAR(light->Le(Vec3(0, 0, -1)).g, 1.0f, 1e-4f);
}

TEST(LightInfiniteFactory, MissingMapThrowsNamingIt) {
    ParamSet ps;
    ps.add(stringParam("string", "mapname", "textures/no_such_sky.pfm"));
    LoadContext ctx;
    ctx.directory = "/nonexistent/scene";
    try {
        makeLight("infinite", ps, Transform(), ctx);
        FAIL() << "no exception";
    } catch (const MissingFileError& e) {
        EXPECT_EQ(e.path(), "textures/no_such_sky.pfm");  // as written in the scene
        EXPECT_NE(std::string(e.what()).find("no_such_sky.pfm"), std::string::npos);
    }
}

TEST(LightInfiniteFactory, MissingMapWithIgnoreMissingWarnsAndUsesConstant) {
    ParamSet ps;
    ps.add(stringParam("string", "mapname", "no_such_sky.exr"));
    ps.add(numberParam("rgb", "L", {1, 2, 3}));
    LoadContext ctx;
    ctx.ignoreMissing = true;
    int before = warningCount();
    auto light = makeLight("infinite", ps, Transform(), ctx);
    EXPECT_GT(warningCount(), before);
    ASSERT_TRUE(light);
    EXPECT_EQ(light->Le(Vec3(0, 1, 0)), Color(1, 2, 3));
    EXPECT_EQ(light->Le(Vec3(0, 0, -1)), Color(1, 2, 3));
}

TEST(LightInfinite, ClassroomSkyMapIsSkyAboveGround) {
    auto path = test::sharedScene("classroom", "textures/Skydome.pfm");
    if (!path) GTEST_SKIP() << "shared classroom scene not found (set VISCACHE_SCENES)";
    Image img = loadImage(*path, false);
    ASSERT_GT(img.width, 0);
    ASSERT_GT(img.height, 0);
    for (const Color& c : img.pixels) {
        ASSERT_TRUE(c.isFinite());
        ASSERT_GE(std::min(c.r, std::min(c.g, c.b)), 0.0f);
    }
    auto bandMean = [&](int y0, int y1) {
        double s = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < img.width; ++x) s += img.at(x, y).luminance();
        return s / (double(y1 - y0) * img.width);
    };
    int band = std::max(1, img.height / 8);
    double top = bandMean(0, band), bottom = bandMean(img.height - band, img.height);
    EXPECT_GT(top, bottom) << "sky (top rows) should be brighter than ground: PFM rows flipped?";
    // The real map also samples consistently.
    InfiniteLight light(Transform(), std::move(img), Color(1.0f));
    Rng rng(27);
    int agree = 0;
    for (int i = 0; i < 2000; ++i) {
        auto s = light.sampleLi(Vec3(), rng.next2D());
        ASSERT_TRUE(s);
        float pdf = light.pdfLi(Vec3(), s->wi, Vec3(), Vec3());
        agree += std::abs(pdf - s->pdf) <= 2e-3f * s->pdf ? 1 : 0;
    }
    EXPECT_GE(agree, 1980);
}

}  // namespace
}  // namespace viscache
