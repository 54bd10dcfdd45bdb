// Point, spot, distant and area lights, and the factory's parameter handling.
#include <gtest/gtest.h>

#include "support/params.h"
#include "viscache/scene/light_factory.h"
#include "viscache/scene/lights/area_light.h"
#include "viscache/scene/lights/distant_light.h"
#include "viscache/scene/lights/point_light.h"
#include "viscache/scene/lights/spot_light.h"
#include "viscache/util/log.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

using test::numberParam;

void expectNear(Vec3 a, Vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(LightPoint, InverseSquareAndTransform) {
    ParamSet ps;
    ps.add(numberParam("rgb", "I", {2, 4, 6}));
    ps.add(numberParam("float", "scale", {0.5}));
    ps.add(numberParam("point", "from", {1, 0, 0}));
    auto light = makeLight("point", ps, Transform::translate(Vec3(0, 2, 0)), LoadContext{});
    ASSERT_TRUE(light);
    EXPECT_TRUE(light->isDelta());
    EXPECT_EQ(light->typeName(), "point");
    auto s = light->sampleLi(Vec3(1, 2, 3), Vec2(0.3f, 0.7f));  // light at (1, 2, 0)
    ASSERT_TRUE(s);
    expectNear(s->wi, Vec3(0, 0, -1));
    EXPECT_FLOAT_EQ(s->distance, 3.0f);
    EXPECT_FLOAT_EQ(s->Li.r, 1.0f / 9.0f);
    EXPECT_FLOAT_EQ(s->Li.b, 3.0f / 9.0f);
    EXPECT_TRUE(s->delta);
    EXPECT_EQ(s->pdf, 1.0f);
    EXPECT_EQ(light->pdfLi(Vec3(1, 2, 3), s->wi, Vec3(1, 2, 0), Vec3(0, 0, 1)), 0.0f);
    EXPECT_NEAR(light->power(), 4 * kPi * Color(1, 2, 3).luminance(), 1e-4f);
}

TEST(LightPoint, RgbScaleOfPbrtV3) {
    ParamSet ps;
    ps.add(numberParam("rgb", "scale", {1, 2, 3}));
    auto light = makeLight("point", ps, Transform(), LoadContext{});
    auto s = light->sampleLi(Vec3(0, 0, 2), Vec2());
    ASSERT_TRUE(s);
    EXPECT_FLOAT_EQ(s->Li.g, 2.0f / 4.0f);
    EXPECT_FLOAT_EQ(s->Li.b, 3.0f / 4.0f);
}

TEST(LightSpot, ConeAndPbrtV3Falloff) {
    ParamSet ps;
    ps.add(numberParam("point", "from", {0, 0, 0}));
    ps.add(numberParam("point", "to", {0, -1, 0}));
    ps.add(numberParam("float", "coneangle", {30}));
    ps.add(numberParam("float", "conedelta", {10}));
    auto light = makeLight("spot", ps, Transform::translate(Vec3(0, 5, 0)), LoadContext{});
    ASSERT_TRUE(light);
    EXPECT_TRUE(light->isDelta());
    auto at = [&](float degrees) {
        // Receiver at distance 1 from the light, `degrees` off the axis (pointing down -y).
        float a = degrees * kPi / 180;
        auto s = light->sampleLi(Vec3(std::sin(a), 5 - std::cos(a), 0), Vec2());
        EXPECT_TRUE(s);
        EXPECT_NEAR(s->distance, 1.0f, 1e-5f);
        return s->Li.g;
    };
    EXPECT_FLOAT_EQ(at(0), 1.0f);
    EXPECT_FLOAT_EQ(at(19), 1.0f);
    EXPECT_EQ(at(31), 0.0f);
    float c = std::cos(25 * kPi / 180), c0 = std::cos(30 * kPi / 180), c1 = std::cos(20 * kPi / 180);
    float d = (c - c0) / (c1 - c0);
    EXPECT_NEAR(at(25), d * d * d * d, 1e-4f);
    // Upwards (behind the light): nothing.
    EXPECT_EQ(light->sampleLi(Vec3(0, 6, 0), Vec2())->Li.g, 0.0f);
    EXPECT_NEAR(light->power(), 2 * kPi * (1 - 0.5f * (c1 + c0)), 1e-5f);
}

TEST(LightDistant, DirectionFromMinusToAndPower) {
    ParamSet ps;
    ps.add(numberParam("rgb", "L", {10, 10, 10}));
    ps.add(numberParam("point", "from", {0, 0, 0}));
    ps.add(numberParam("point", "to", {0, 0, -2}));
    // Rotate +z onto +y: the light should come from +y.
    auto light = makeLight("distant", ps, Transform::rotate(-90, Vec3(1, 0, 0)), LoadContext{});
    ASSERT_TRUE(light);
    auto s = light->sampleLi(Vec3(3, 4, 5), Vec2(0.1f, 0.2f));
    ASSERT_TRUE(s);
    expectNear(s->wi, Vec3(0, 1, 0));
    EXPECT_EQ(s->distance, kInfinity);
    EXPECT_EQ(s->Li, Color(10.0f));
    EXPECT_TRUE(s->delta);
    EXPECT_EQ(light->pdfLi(Vec3(), s->wi, Vec3(), Vec3()), 0.0f);
    EXPECT_EQ(light->power(), 0.0f);  // before preprocess the scene size is unknown
    light->preprocess(Vec3(-1, -1, -1), Vec3(1, 1, 1));
    EXPECT_NEAR(light->power(), 10 * kPi * 3, 1e-3f);
}

TEST(LightFactory, UnknownTypeWarnsAndReturnsNull) {
    int before = warningCount();
    auto light = makeLight("goniometric", ParamSet{}, Transform(), LoadContext{});
    EXPECT_EQ(light, nullptr);
    EXPECT_GT(warningCount(), before);
}

/// A square of side `side` centred at `centre` in the plane y = centre.y, wound so that the
/// geometric normal cross(p1 - p0, p2 - p0) points down (-y), like the Cornell box light.
TriangleMesh downQuad(Vec3 centre, float side, Color L) {
    float h = side / 2;
    TriangleMesh m;
    m.positions = {centre + Vec3(-h, 0, -h), centre + Vec3(h, 0, -h), centre + Vec3(h, 0, h),
                   centre + Vec3(-h, 0, h)};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.emission = L;
    return m;
}

/// Index of the triangle of `m` that holds point x (a test-side ray cast).
uint32_t triangleHolding(const TriangleMesh& m, Vec3 x) {
    for (uint32_t t = 0; t < m.triangleCount(); ++t) {
        Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
             c = m.positions[m.indices[3 * t + 2]];
        Vec3 n = cross(b - a, c - a);
        float area2 = length(n);
        if (std::abs(dot(x - a, n / area2)) > 1e-4f) continue;
        float sum = length(cross(b - x, c - x)) + length(cross(c - x, a - x)) +
                    length(cross(a - x, b - x));
        if (std::abs(sum - area2) < 1e-4f * area2) return t;
    }
    return kInvalidId;
}

Vec3 unflippedNormal(const TriangleMesh& m, uint32_t t) {
    Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
         c = m.positions[m.indices[3 * t + 2]];
    return normalize(cross(b - a, c - a));
}

TEST(LightArea, SampleLiPdfMatchesPdfLiAndEmission) {
    // A bent (non-planar) mesh: two triangles of different areas and orientations.
    TriangleMesh m;
    m.positions = {Vec3(0, 2, 0), Vec3(1, 2, 0), Vec3(1, 2, 1), Vec3(0, 3, 2)};
    m.indices = {0, 1, 2, 0, 3, 2};
    m.emission = Color(5, 4, 3);
    auto light = makeAreaLight(m);
    ASSERT_TRUE(light);
    EXPECT_FALSE(light->isDelta());
    EXPECT_FALSE(light->isInfinite());
    Rng rng(11);
    int emitting = 0;
    const Vec3 p(0.3f, 0.0f, 0.4f);
    for (int i = 0; i < 2000; ++i) {
        auto s = light->sampleLi(p, rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_FALSE(s->delta);
        Vec3 x = p + s->wi * s->distance;
        uint32_t t = triangleHolding(m, x);
        ASSERT_NE(t, kInvalidId) << "sampled point off the mesh";
        Vec3 ng = unflippedNormal(m, t);
        EXPECT_NEAR(light->pdfLi(p, s->wi, x, ng), s->pdf, 1e-3f * s->pdf);
        // The integrator sees the same emission for a hit at x as sampleLi reports.
        Color e = light->emittedAt(t, ng, -s->wi);
        EXPECT_EQ(e, s->Li);
        emitting += s->Li.isBlack() ? 0 : 1;
    }
    // Triangle 0 is wound to face down (towards p), triangle 1 up-ish (away): both cases occur.
    EXPECT_GT(emitting, 0);
    EXPECT_LT(emitting, 2000);
}

/// Irradiance at the point below the corner of an a x b rectangle at height c from a
/// Lambertian emitter of radiance L (the rectangle-to-point form factor, e.g. Howell's
/// catalogue C-11): E = L/2 [a/A atan(b/A) + b/B atan(a/B)], A = sqrt(a^2+c^2), B = sqrt(b^2+c^2).
double cornerIrradiance(double L, double a, double b, double c) {
    double A = std::sqrt(a * a + c * c), B = std::sqrt(b * b + c * c);
    return L / 2 * (a / A * std::atan(b / A) + b / B * std::atan(a / B));
}

TEST(LightArea, IrradianceMatchesSquareFormFactor) {
    const float side = 1.0f, height = 0.8f, L = 3.0f;
    TriangleMesh m = downQuad(Vec3(0, height, 0), side, Color(L));
    auto light = makeAreaLight(m);
    const Vec3 p(0, 0, 0), n(0, 1, 0);
    const int N = 100000;
    double sum = 0, sum2 = 0;
    Rng rng(12);
    for (int i = 0; i < N; ++i) {
        auto s = light->sampleLi(p, rng.next2D());
        ASSERT_TRUE(s);
        double v = s->Li.g * std::max(0.0f, dot(n, s->wi)) / s->pdf;
        sum += v;
        sum2 += v * v;
    }
    double mean = sum / N, var = sum2 / N - mean * mean;
    double expected = 4 * cornerIrradiance(L, side / 2, side / 2, height);
    // 5 standard errors: fails by chance about once in 3 million runs.
    EXPECT_NEAR(mean, expected, 5 * std::sqrt(var / N) + 1e-6) << "stderr " << std::sqrt(var / N);
    EXPECT_NEAR(light->power(), L * kPi * side * side, 1e-4f);
    EXPECT_FLOAT_EQ(static_cast<const AreaLight&>(*light).area(), 1.0f);
}

TEST(LightArea, OneSidedEmitsBelowOnly) {
    TriangleMesh m = downQuad(Vec3(0, 1, 0), 1.0f, Color(2.0f));
    auto light = makeAreaLight(m);
    auto below = light->sampleLi(Vec3(0, 0, 0), Vec2(0.3f, 0.3f));
    auto above = light->sampleLi(Vec3(0, 2, 0), Vec2(0.3f, 0.3f));
    ASSERT_TRUE(below && above);
    EXPECT_EQ(below->Li, Color(2.0f));
    EXPECT_TRUE(above->Li.isBlack());
    EXPECT_GT(above->pdf, 0.0f);  // the pdf stays valid: pdfLi agrees with it either way
    Vec3 ng(0, -1, 0);
    EXPECT_EQ(light->emitted(ng, Vec3(0, -1, 0)), Color(2.0f));
    EXPECT_TRUE(light->emitted(ng, Vec3(0, 1, 0)).isBlack());
    EXPECT_EQ(light->emittedAt(1, ng, Vec3(0.1f, -1, 0)), Color(2.0f));
    EXPECT_TRUE(light->emittedAt(1, ng, Vec3(0.1f, 1, 0)).isBlack());
}

TEST(LightArea, FlipNormalsAndTwoSided) {
    TriangleMesh m = downQuad(Vec3(0, 1, 0), 1.0f, Color(2.0f));
    m.flipNormals = true;
    auto flipped = makeAreaLight(m);
    EXPECT_TRUE(flipped->sampleLi(Vec3(0, 0, 0), Vec2(0.5f, 0.5f))->Li.isBlack());
    EXPECT_EQ(flipped->sampleLi(Vec3(0, 2, 0), Vec2(0.5f, 0.5f))->Li, Color(2.0f));
    EXPECT_EQ(flipped->emittedAt(0, Vec3(0, -1, 0), Vec3(0, 1, 0)), Color(2.0f));
    EXPECT_TRUE(flipped->emittedAt(0, Vec3(0, -1, 0), Vec3(0, -1, 0)).isBlack());

    m.flipNormals = false;
    m.twoSidedEmission = true;
    auto two = makeAreaLight(m);
    EXPECT_EQ(two->sampleLi(Vec3(0, 0, 0), Vec2(0.5f, 0.5f))->Li, Color(2.0f));
    EXPECT_EQ(two->sampleLi(Vec3(0, 2, 0), Vec2(0.5f, 0.5f))->Li, Color(2.0f));
    EXPECT_EQ(two->emittedAt(0, Vec3(0, -1, 0), Vec3(0, 1, 0)), Color(2.0f));
    EXPECT_NEAR(two->power(), 2 * 2 * kPi, 1e-4f);
}

TEST(LightArea, VertexNormalsOrientEachTriangle) {
    // Triangle 0 is wound downwards, triangle 1 upwards; the vertex normals all point down,
    // so (pbrt-v3) both emit downwards, and flipNormals does not override the normals.
    TriangleMesh m;
    m.positions = {Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)};
    m.indices = {0, 1, 2, 0, 3, 2};
    m.normals.assign(4, Vec3(0, -1, 0));
    m.emission = Color(1.0f);
    m.flipNormals = true;
    ASSERT_GT(unflippedNormal(m, 1).y, 0.0f);
    auto light = makeAreaLight(m);
    const auto& area = static_cast<const AreaLight&>(*light);
    expectNear(area.emittingNormal(0), Vec3(0, -1, 0));
    expectNear(area.emittingNormal(1), Vec3(0, -1, 0));
    EXPECT_EQ(light->emittedAt(0, unflippedNormal(m, 0), Vec3(0, -1, 0)), Color(1.0f));
    EXPECT_EQ(light->emittedAt(1, unflippedNormal(m, 1), Vec3(0, -1, 0)), Color(1.0f));
    EXPECT_TRUE(light->emittedAt(1, unflippedNormal(m, 1), Vec3(0, 1, 0)).isBlack());
    Rng rng(13);
    for (int i = 0; i < 200; ++i) {
        auto s = light->sampleLi(Vec3(0.5f, 0, 0.5f), rng.next2D());
        ASSERT_TRUE(s);
        EXPECT_EQ(s->Li, Color(1.0f));
    }
}

TEST(LightArea, DegenerateMeshNeverSamples) {
    TriangleMesh m;
    m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    m.indices = {0, 1, 2};
    m.emission = Color(1.0f);
    auto light = makeAreaLight(m);
    EXPECT_FALSE(light->sampleLi(Vec3(0, 1, 0), Vec2(0.5f, 0.5f)));
    EXPECT_EQ(light->power(), 0.0f);
    EXPECT_EQ(light->pdfLi(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(), Vec3(0, 1, 0)), 0.0f);
}

}  // namespace
}  // namespace viscache
