// Light::sampleLe: the rays instant radiosity traces from area, distant, infinite, point and
// spot lights.
#include <gtest/gtest.h>

#include <cmath>

#include "viscache/scene/light_factory.h"
#include "viscache/scene/lights/area_light.h"
#include "viscache/scene/lights/distant_light.h"
#include "viscache/scene/lights/infinite_light.h"
#include "viscache/scene/lights/point_light.h"
#include "viscache/scene/lights/spot_light.h"
#include "viscache/util/rng.h"
#include "viscache/util/transform.h"

namespace viscache {
namespace {

/// Irradiance at the point below the corner of an a x b rectangle at height c from a
/// Lambertian emitter of radiance L (rectangle-to-point form factor, Howell's C-11).
double cornerIrradiance(double L, double a, double b, double c) {
    double A = std::sqrt(a * a + c * c), B = std::sqrt(b * b + c * c);
    return L / 2 * (a / A * std::atan(b / A) + b / B * std::atan(a / B));
}

/// Irradiance at (x, 0, z) from the square [-h, h]^2 at height c: four corner rectangles.
double squareIrradiance(double L, double h, double c, double x, double z) {
    return cornerIrradiance(L, h - x, h - z, c) + cornerIrradiance(L, h + x, h - z, c) +
           cornerIrradiance(L, h - x, h + z, c) + cornerIrradiance(L, h + x, h + z, c);
}

TEST(LightEmission, AreaLightRaysCarryItsFluxToTheFloorByTheFormFactor) {
    // A down-facing unit square at height 0.8: the flux that light tracing deposits on the
    // floor square [-0.4, 0.4]^2 must equal the integral of the analytic irradiance there.
    const float L = 3.0f, h = 0.5f, height = 0.8f, region = 0.4f;
    TriangleMesh m;
    m.positions = {Vec3(-h, height, -h), Vec3(h, height, -h), Vec3(h, height, h), Vec3(-h, height, h)};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.emission = Color(L);
    auto light = makeAreaLight(m);
    ASSERT_TRUE(light);
    const int N = 200000;
    Rng rng(5);
    double flux = 0, cosSum = 0;
    for (int i = 0; i < N; ++i) {
        auto e = light->sampleLe(rng.next2D(), rng.next2D());
        ASSERT_TRUE(e);
        EXPECT_NEAR(e->origin.y, height, 1e-5f);
        ASSERT_LT(e->dir.y, 0.0f) << "a one-sided emitter facing down emits downwards";
        // Each sample carries L * area * pi: the light's power.
        EXPECT_NEAR(e->weight.g, L * kPi, 1e-3f);
        cosSum += -e->dir.y;
        float t = -e->origin.y / e->dir.y;
        Vec3 x = e->origin + e->dir * t;
        if (std::abs(x.x) < region && std::abs(x.z) < region) flux += e->weight.g;
    }
    flux /= N;
    // Cosine-weighted directions: E[cos] = 2/3.
    EXPECT_NEAR(cosSum / N, 2.0 / 3.0, 0.005);
    double expected = 0;
    const int grid = 64;
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
            double x = -region + (i + 0.5) * 2 * region / grid;
            double z = -region + (j + 0.5) * 2 * region / grid;
            expected += squareIrradiance(L, h, height, x, z) * sqr(2 * region / grid);
        }
    // The hit fraction is about 0.4: the binomial standard error is about 0.3%.
    EXPECT_NEAR(flux, expected, 0.015 * expected);
}

TEST(LightEmission, TwoSidedAreaLightEmitsBothWays) {
    TriangleMesh m;
    m.positions = {Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1)};
    m.indices = {0, 1, 2};
    m.emission = Color(2.0f);
    m.twoSidedEmission = true;
    auto light = makeAreaLight(m);
    Rng rng(3);
    int up = 0;
    for (int i = 0; i < 4000; ++i) {
        auto e = light->sampleLe(rng.next2D(), rng.next2D());
        ASSERT_TRUE(e);
        up += e->dir.y > 0;
        EXPECT_NEAR(e->weight.r, 2.0f * 0.5f * kPi * 2.0f, 1e-3f);  // L * area * pi * 2
    }
    EXPECT_NEAR(up / 4000.0, 0.5, 0.03);
}

TEST(LightEmission, DistantLightRaysCrossTheSceneUniformly) {
    DistantLight light(Vec3(0, 1, 1), Color(4.0f));
    light.preprocess(Vec3(-1, -1, -1), Vec3(1, 1, 1));
    const float R = std::sqrt(3.0f);
    const Vec3 w = normalize(Vec3(0, 1, 1));
    Rng rng(8);
    int inner = 0;
    const int N = 20000;
    for (int i = 0; i < N; ++i) {
        auto e = light.sampleLe(rng.next2D(), rng.next2D());
        ASSERT_TRUE(e);
        EXPECT_NEAR(dot(e->dir, -w), 1.0f, 1e-5f);
        // Starts on the disc of radius R, R in front of the centre towards the light.
        EXPECT_NEAR(dot(e->origin, w), R, 1e-4f);
        Vec3 lateral = e->origin - w * dot(e->origin, w);
        EXPECT_LE(length(lateral), R * 1.0001f);
        inner += length(lateral) < R / 2;
        EXPECT_NEAR(e->weight.g, 4.0f * kPi * R * R, 1e-2f);  // E * disc area: the power
    }
    EXPECT_NEAR(inner / double(N), 0.25, 0.01);
}

TEST(LightEmission, ConstantInfiniteLightFluxIsRadianceTimesSphereTimesDisc) {
    InfiniteLight light(Transform(), Color(0.5f));
    light.preprocess(Vec3(-1, -2, -2), Vec3(1, 2, 2));  // radius 3
    Rng rng(4);
    const int N = 20000;
    double sum = 0;
    Vec3 meanDir;
    for (int i = 0; i < N; ++i) {
        auto e = light.sampleLe(rng.next2D(), rng.next2D());
        ASSERT_TRUE(e);
        sum += e->weight.g;
        meanDir += e->dir;
        // Rays start outside the scene's bounding sphere, heading towards it.
        EXPECT_NEAR(dot(e->origin, e->dir), -3.0f, 1e-3f);
    }
    // Le = 0.5 from every direction: flux through the disc pi R^2 integrated over 4 pi.
    EXPECT_NEAR(sum / N, 0.5 * 4 * kPi * kPi * 9, 1e-2);
    EXPECT_LT(length(meanDir / float(N)), 0.03f);
}

TEST(LightEmission, PointLightRaysLeaveUniformlyWithItsFlux) {
    const Vec3 position(1, 2, 3);
    const Color I(2.0f, 1.0f, 0.5f);
    PointLight light(position, I);
    const int N = 100000;
    Rng rng(7);
    Vec3 meanDir;
    double upper = 0, flux = 0;
    for (int i = 0; i < N; ++i) {
        auto e = light.sampleLe(rng.next2D(), rng.next2D());
        ASSERT_TRUE(e);
        EXPECT_EQ(e->origin, position);
        EXPECT_NEAR(length(e->dir), 1.0f, 1e-5f);
        meanDir += e->dir;
        upper += e->dir.y > 0.5f;  // the cap above 60 degrees from +y: a quarter of the sphere
        flux += e->weight.r;
    }
    EXPECT_LT(length(meanDir / float(N)), 0.01f);
    EXPECT_NEAR(upper / N, 0.25, 0.005);
    // The flux of an isotropic source of intensity I is 4 pi I.
    EXPECT_NEAR(flux / N, 4.0 * kPi * I.r, 1e-3 * 4.0 * kPi * I.r);
}

TEST(LightEmission, SpotLightRaysStayInTheConeAndCarryItsFlux) {
    // Pointing down -y from (0, 5, 0): a 30 degree cone with a 10 degree soft edge.
    const Transform toWorld =
        Transform::lookAt(Vec3(0, 5, 0), Vec3(0, 0, 0), Vec3(0, 0, 1)).inverse();
    const Color I(3.0f);
    const float total = 30.0f, delta = 10.0f;
    SpotLight light(toWorld, I, total, delta);
    const double cosTotal = std::cos(total * kPi / 180),
                 cosStart = std::cos((total - delta) * kPi / 180);
    const int N = 200000;
    Rng rng(11);
    double flux = 0;
    for (int i = 0; i < N; ++i) {
        auto e = light.sampleLe(rng.next2D(), rng.next2D());
        if (!e) continue;  // the very rim of the cone carries nothing
        EXPECT_NEAR(e->origin.y, 5.0f, 1e-5f);
        ASSERT_GE(-e->dir.y, cosTotal - 1e-5) << "outside the cone";
        flux += e->weight.g;
    }
    // Integral of I falloff over the sphere: full inside the inner cone, the quartic
    // (cos - cos total)^4 / (cos start - cos total)^4 across the edge, whose integral over
    // cos is a fifth of the edge's width.
    const double expected = 2 * kPi * I.g * ((1 - cosStart) + (cosStart - cosTotal) / 5);
    EXPECT_NEAR(flux / N, expected, 0.01 * expected);
}

}  // namespace
}  // namespace viscache
