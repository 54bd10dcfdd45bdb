#include "viscache/scene/light_sampler.h"

#include <gtest/gtest.h>

#include "support/chi_square.h"
#include "viscache/scene/lights/distant_light.h"
#include "viscache/scene/lights/point_light.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

std::vector<std::unique_ptr<Light>> pointLights(const std::vector<float>& intensities) {
    std::vector<std::unique_ptr<Light>> lights;
    for (float i : intensities) lights.push_back(std::make_unique<PointLight>(Vec3(), Color(i)));
    return lights;
}

TEST(LightSampler, ChoosesProportionallyToPower) {
    auto lights = pointLights({1.0f, 3.0f, 0.0f, 6.0f});
    LightSampler sampler(lights);
    ASSERT_EQ(sampler.size(), 4u);
    EXPECT_FLOAT_EQ(sampler.pmf(size_t(0)), 0.1f);
    EXPECT_FLOAT_EQ(sampler.pmf(size_t(1)), 0.3f);
    EXPECT_EQ(sampler.pmf(size_t(2)), 0.0f);
    EXPECT_FLOAT_EQ(sampler.pmf(lights[3].get()), 0.6f);
    EXPECT_EQ(sampler.pmf(size_t(4)), 0.0f);
    PointLight stranger(Vec3(), Color(1.0f));
    EXPECT_EQ(sampler.pmf(&stranger), 0.0f);

    const int n = 100000;
    std::vector<double> observed(4, 0), expected(4, 0);
    Rng rng(31);
    for (int i = 0; i < n; ++i) {
        float pmf = 0;
        const Light* l = sampler.sample(rng.nextFloat(), &pmf);
        ASSERT_NE(l, nullptr);
        ASSERT_FLOAT_EQ(pmf, sampler.pmf(l));
        for (size_t k = 0; k < 4; ++k)
            if (lights[k].get() == l) observed[k] += 1;
    }
    for (size_t k = 0; k < 4; ++k) expected[k] = n * sampler.pmf(k);
    auto r = test::chiSquare(observed, expected);
    EXPECT_EQ(r.impossible, 0);
    EXPECT_GT(r.pValue, 1e-3) << "chi2 = " << r.statistic;
}

TEST(LightSampler, UniformWhenAllPowersAreZero) {
    auto lights = pointLights({0.0f, 0.0f, 0.0f});
    LightSampler sampler(lights);
    for (size_t k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(sampler.pmf(k), 1.0f / 3.0f);
    float pmf = 0;
    EXPECT_EQ(sampler.sample(0.9f, &pmf), lights[2].get());
    EXPECT_FLOAT_EQ(pmf, 1.0f / 3.0f);
}

TEST(LightSampler, SingleAndNoLights) {
    auto one = pointLights({0.0f});
    LightSampler single(one);
    float pmf = 0;
    EXPECT_EQ(single.sample(0.5f, &pmf), one[0].get());
    EXPECT_EQ(pmf, 1.0f);

    std::vector<std::unique_ptr<Light>> none;
    LightSampler empty(none);
    EXPECT_EQ(empty.size(), 0u);
    pmf = 1;
    EXPECT_EQ(empty.sample(0.5f, &pmf), nullptr);
    EXPECT_EQ(pmf, 0.0f);
}

TEST(LightSampler, UsesPowerAfterPreprocess) {
    // A distant light's power needs the scene size; built after preprocess it gets its share.
    std::vector<std::unique_ptr<Light>> lights;
    lights.push_back(std::make_unique<PointLight>(Vec3(), Color(1.0f)));  // 4 pi
    lights.push_back(std::make_unique<DistantLight>(Vec3(0, 1, 0), Color(4.0f)));
    lights[1]->preprocess(Vec3(-1, 0, 0), Vec3(1, 0, 0));  // radius 1: power 4 pi
    LightSampler sampler(lights);
    EXPECT_NEAR(sampler.pmf(size_t(0)), 0.5f, 1e-5f);
    float ur = -1;
    size_t i = sampler.sampleIndex(0.75f, nullptr, &ur);
    EXPECT_EQ(i, 1u);
    EXPECT_NEAR(ur, 0.5f, 1e-5f);
}

}  // namespace
}  // namespace viscache
