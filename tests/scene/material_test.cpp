// BSDF tests: consistency of eval/pdf/sample, white-furnace albedo, energy conservation and
// chi-square fits for every material (Nori-style statistical tests with derived tolerances).
#include <gtest/gtest.h>

#include <memory>

#include "support/bsdf_test_util.h"
#include "viscache/scene/fresnel.h"
#include "viscache/scene/lobe_mix.h"
#include "viscache/scene/materials.h"
#include "viscache/scene/mix_material.h"
#include "viscache/scene/textures.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

using test::direction;

ColorTexturePtr rgb(Color c) { return std::make_shared<ConstantTexture<Color>>(c); }
ColorTexturePtr grey(float v) { return rgb(Color(v)); }
FloatTexturePtr scalar(float v) { return std::make_shared<ConstantTexture<float>>(v); }
Roughness rough(float au, float av = -1) {
    return {scalar(au), scalar(av < 0 ? au : av), false};
}

std::shared_ptr<const Material> matte(float kd, float sigma = 0) {
    return std::make_shared<MatteMaterial>(grey(kd), scalar(sigma));
}
std::shared_ptr<const Material> plastic(float kd, float ks, float alpha) {
    return std::make_shared<PlasticMaterial>(grey(kd), grey(ks), rough(alpha));
}
std::shared_ptr<const Material> substrate(float kd, float ks, float au, float av) {
    return std::make_shared<SubstrateMaterial>(grey(kd), grey(ks), rough(au, av));
}
std::shared_ptr<const Material> metal(float au, float av = -1) {
    return std::make_shared<MetalMaterial>(rgb(Color(0.200438f, 0.924033f, 1.10221f)),
                                           rgb(Color(3.91295f, 2.45285f, 2.14219f)),
                                           rough(au, av));
}
/// A metal whose Fresnel is ~1 everywhere (huge k): the GGX lobe alone, for energy checks.
std::shared_ptr<const Material> whiteMetal(float alpha) {
    return std::make_shared<MetalMaterial>(grey(0.0f), grey(1e4f), rough(alpha));
}
std::shared_ptr<const Material> glass(float alpha, float eta = 1.5f) {
    return std::make_shared<GlassMaterial>(grey(1), grey(1), scalar(eta), rough(alpha));
}
std::shared_ptr<const Material> uber(float kd, float ks, float opacity, float alpha = 0.1f) {
    UberParams p;
    p.kd = grey(kd);
    p.ks = grey(ks);
    p.kr = grey(0);
    p.kt = grey(0);
    p.opacity = grey(opacity);
    p.eta = scalar(1.5f);
    p.roughness = rough(alpha);
    return std::make_shared<UberMaterial>(std::move(p));
}

struct Case {
    std::string name;
    std::shared_ptr<const Material> material;
    bool bothSides = false;  ///< transmissive: test wo below the surface too
};

/// Every non-delta BSDF at several roughnesses, including anisotropic and mixed lobes.
std::vector<Case> smoothCases() {
    return {
        {"lambert", matte(0.8f)},
        {"oren-nayar", matte(0.8f, 20)},
        {"plastic a=0.1", plastic(0.5f, 0.5f, 0.1f)},
        {"plastic a=0.5", plastic(0.5f, 0.5f, 0.5f)},
        {"substrate a=0.1", substrate(0.5f, 0.5f, 0.1f, 0.1f)},
        {"substrate aniso", substrate(0.5f, 0.04f, 0.05f, 0.3f)},
        {"metal a=0.1", metal(0.1f)},
        {"metal a=0.4", metal(0.4f)},
        {"metal aniso", metal(0.1f, 0.4f)},
        {"rough glass a=0.2", glass(0.2f), true},
        {"rough glass a=0.5", glass(0.5f), true},
        {"uber curtain", uber(1, 0, 0.53f), true},
        {"uber coated", uber(0.4f, 0.4f, 1, 0.2f)},
    };
}

std::vector<Vec3> outgoing(bool bothSides) {
    std::vector<Vec3> wos = {direction(1.0f, 0), direction(0.8f, 0.3f), direction(0.4f, 2.0f),
                             direction(0.1f, 4.0f)};
    if (bothSides) {
        wos.push_back(direction(-0.9f, 1.0f));
        wos.push_back(direction(-0.3f, 5.0f));
    }
    return wos;
}

const Vec2 kUv(0.3f, 0.6f);

// The pdf is a density of the sampler's successful directions: its integral over the sphere
// is the probability that sample() returns a non-delta direction, so never above 1.
// Tolerance: 5 standard errors of the stratified estimate (from 4 independent jittered
// repeats) plus 2e-3 for the discretisation of the peaked lobes.
TEST(MaterialPdf, IntegratesToAtMostOne) {
    for (const Case& c : smoothCases())
        for (Vec3 wo : outgoing(c.bothSides)) {
            auto e = test::integrateSphere(
                [&](Vec3 wi) { return c.material->pdf(kUv, wo, wi); }, 400, 800);
            EXPECT_LE(e.mean, 1 + 5 * e.stderror + 2e-3) << c.name << " wo.z=" << wo.z;
        }
}

// Diffuse lobes are cosine-sampled with no rejection: the pdf integrates to 1. A GGX lobe
// loses only the reflections of microfacets that point below the horizon: little for rough
// lobes seen from above the horizon (visible normals), so >= 0.9 at wo.z >= 0.8.
TEST(MaterialPdf, IntegratesToOneForDiffuseAndNearlyForGlossy) {
    std::vector<std::pair<Case, double>> cases = {
        {{"lambert", matte(0.8f)}, 1.0},
        {{"oren-nayar", matte(0.8f, 30)}, 1.0},
        {{"metal a=0.3", metal(0.3f)}, 0.9},
        {{"substrate a=0.3", substrate(0.5f, 0.5f, 0.3f, 0.3f)}, 0.9},
    };
    for (const auto& [c, lower] : cases)
        for (Vec3 wo : {direction(1.0f, 0), direction(0.8f, 1)}) {
            auto e = test::integrateSphere(
                [&](Vec3 wi) { return c.material->pdf(kUv, wo, wi); }, 400, 800);
            double tol = 5 * e.stderror + 2e-3;
            EXPECT_LE(e.mean, 1 + tol) << c.name;
            EXPECT_GE(e.mean, lower - tol) << c.name;
        }
}

// White-furnace consistency: the sampler's estimate of the directional albedo (mean of
// f |cos| / pdf over non-delta samples) equals the integral of f |cos| over the sphere.
// Tolerance: 5 combined standard errors (sample variance over N and the spread of the
// stratified repeats) plus 3e-3 relative, for the integration of the peaked lobes.
TEST(MaterialAlbedo, SampledEstimateMatchesIntegral) {
    for (const Case& c : smoothCases())
        for (Vec3 wo : outgoing(c.bothSides)) {
            auto integral = test::integrateSphere(
                [&](Vec3 wi) {
                    return double(c.material->eval(kUv, wo, wi).average()) * std::abs(wi.z);
                },
                400, 800);
            auto stats = test::sampleStats(*c.material, kUv, wo, 200000);
            double tol = 5 * std::hypot(integral.stderror, stats.smoothAlbedo.stderror) +
                         3e-3 * std::max(1.0, integral.mean);
            EXPECT_NEAR(stats.smoothAlbedo.mean, integral.mean, tol)
                << c.name << " wo.z=" << wo.z;
            EXPECT_EQ(stats.failures, 0) << c.name << ": sample() disagrees with eval/pdf";
            EXPECT_EQ(stats.nonFinite, 0) << c.name;
        }
}

// Energy conservation with white parameters: total albedo (delta lobes included) <= 1 within
// 5 standard errors. Glass is tested from outside only: refraction out of glass scales
// radiance by eta^2 (radiance transport), so its albedo there may exceed 1 legitimately.
TEST(MaterialAlbedo, AtMostOneForWhiteParameters) {
    std::vector<Case> cases = {
        {"lambert", matte(1)},
        {"oren-nayar", matte(1, 40)},
        {"plastic a=0.05", plastic(0.5f, 0.5f, 0.05f)},
        {"plastic a=0.6", plastic(0.5f, 0.5f, 0.6f)},
        {"plastic smooth", plastic(0.5f, 0.5f, 0.0f)},
        {"substrate a=0.1", substrate(1, 1, 0.1f, 0.1f)},
        {"substrate kd only", substrate(1, 0, 0.3f, 0.3f)},
        {"substrate coat", substrate(1, 0.04f, 0.05f, 0.05f)},
        {"ggx a=0.05", whiteMetal(0.05f)},
        {"ggx a=0.3", whiteMetal(0.3f)},
        {"ggx a=1", whiteMetal(1.0f)},
        {"mirror", std::make_shared<MirrorMaterial>(grey(1))},
        {"glass smooth", glass(0)},
        {"glass a=0.3", glass(0.3f)},
        {"uber curtain", uber(1, 0, 0.53f)},
        {"uber white", uber(0.5f, 0.5f, 1)},
    };
    for (const Case& c : cases)
        for (Vec3 wo : outgoing(false)) {
            auto stats = test::sampleStats(*c.material, kUv, wo, 200000);
            EXPECT_LE(stats.totalAlbedo.mean, 1 + 5 * stats.totalAlbedo.stderror + 1e-4)
                << c.name << " wo.z=" << wo.z;
        }
}

// A GGX lobe with Fresnel 1 seen at normal incidence: visible normals are distributed as
// D(wm) cos(wm), for which P(theta_m < 45 deg) = 1 / (1 + alpha^2) (the GGX CDF in tan^2);
// normals beyond 45 deg reflect below the horizon and are lost, the rest are weighted by
// G2/G1 in (0.8, 1] for these alphas. So the albedo lies in [0.8, 1] / (1 + alpha^2): this
// pins the sampled distribution and the masking against analytic values.
TEST(MicrofacetGgx, WhiteLobeAlbedoAtNormalIncidence) {
    for (float alpha : {0.05f, 0.2f, 0.5f}) {
        auto stats = test::sampleStats(*whiteMetal(alpha), kUv, Vec3(0, 0, 1), 100000);
        double bound = 1 / (1 + double(alpha) * alpha);
        double tol = 5 * stats.totalAlbedo.stderror;
        EXPECT_GT(stats.totalAlbedo.mean, 0.8 * bound - tol) << alpha;
        EXPECT_LE(stats.totalAlbedo.mean, bound + tol) << alpha;
    }
}

// Lambert with Kd = 1 is cosine-sampled, so each sample's weight f cos / pdf is exactly 1.
TEST(MaterialLambert, WhiteFurnaceIsExactlyOne) {
    auto m = matte(1);
    Rng rng(3);
    for (int i = 0; i < 10000; ++i) {
        Vec3 wo = direction(0.05f + 0.95f * rng.nextFloat(), 2 * kPi * rng.nextFloat());
        auto s = m->sample(kUv, wo, rng.nextFloat(), rng.next2D());
        if (!s) continue;  // only the disc centre's exact horizon can fail
        ASSERT_FALSE(s->specular);
        EXPECT_NEAR(s->f.average() * s->wi.z / s->pdf, 1.0f, 1e-5f);
    }
}

TEST(MaterialOpaque, ZeroBelowTheSurface) {
    for (const auto& m : {matte(0.5f), plastic(0.5f, 0.5f, 0.2f), metal(0.2f),
                          substrate(0.5f, 0.5f, 0.2f, 0.2f)}) {
        Vec3 up = direction(0.7f, 0.2f), down = direction(-0.7f, 1.2f);
        EXPECT_TRUE(m->eval(kUv, down, up).isBlack()) << m->typeName();
        EXPECT_TRUE(m->eval(kUv, up, down).isBlack()) << m->typeName();
        EXPECT_EQ(m->pdf(kUv, up, down), 0) << m->typeName();
        EXPECT_FALSE(m->sample(kUv, down, 0.5f, Vec2(0.3f, 0.3f))) << m->typeName();
        EXPECT_FALSE(m->sample(kUv, Vec3(1, 0, 0), 0.5f, Vec2(0.3f, 0.3f))) << m->typeName();
        EXPECT_FALSE(m->isTransmissive());
    }
}

// Reciprocity f(wo, wi) = f(wi, wo) for the reflection models that are reciprocal.
TEST(MaterialReciprocity, ReflectionModelsAreSymmetric) {
    Rng rng(5);
    for (const auto& m : {matte(0.7f), matte(0.7f, 25), plastic(0.4f, 0.6f, 0.3f), metal(0.2f, 0.5f),
                          substrate(0.5f, 0.3f, 0.2f, 0.2f)})
        for (int i = 0; i < 200; ++i) {
            Vec3 a = direction(0.05f + 0.95f * rng.nextFloat(), 2 * kPi * rng.nextFloat());
            Vec3 b = direction(0.05f + 0.95f * rng.nextFloat(), 2 * kPi * rng.nextFloat());
            Color fab = m->eval(kUv, a, b), fba = m->eval(kUv, b, a);
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(fab[ch], fba[ch], 1e-4f * std::max(1.0f, fab[ch])) << m->typeName();
        }
}

// Chi-square goodness of fit of each sampler against its pdf (Nori's warp test). Each case
// is tested at significance 1e-3; with ~40 cases a false alarm has probability ~4%, and
// the fixed seed makes the outcome deterministic.
TEST(MaterialSampling, ChiSquareAgainstPdf) {
    for (const Case& c : smoothCases())
        for (Vec3 wo : {direction(0.9f, 0.4f), direction(0.3f, 1.3f)}) {
            double p = test::chiSquarePValue(*c.material, kUv, wo);
            EXPECT_GT(p, 1e-3) << c.name << " wo.z=" << wo.z;
        }
    for (const Case& c : smoothCases())
        if (c.bothSides) {
            double p = test::chiSquarePValue(*c.material, kUv, direction(-0.6f, 2.1f));
            EXPECT_GT(p, 1e-3) << c.name << " from below";
        }
}

// Smooth glass: reflection with probability F and refraction with 1 - F, weights Kr = 1 and
// Kt / eta'^2, Snell's law, and the pdf convention of delta lobes.
TEST(MaterialGlass, SmoothProbabilitiesMatchFresnel) {
    const float eta = 1.5f;
    auto m = glass(0, eta);
    EXPECT_FALSE(m->hasSmoothLobes());
    EXPECT_TRUE(m->isTransmissive());
    for (float cosO : {0.95f, 0.5f, 0.1f, -0.9f, -0.5f}) {
        Vec3 wo = direction(cosO, 0.7f);
        float f = frDielectric(cosO, eta);
        auto r = m->sample(kUv, wo, 0.5f * f, Vec2(0.5f, 0.5f));  // uLobe < F: reflection
        ASSERT_TRUE(r);
        EXPECT_TRUE(r->specular);
        EXPECT_NEAR(r->pdf, f, 1e-6f);
        EXPECT_NEAR(r->wi.z, wo.z, 1e-6f);
        EXPECT_NEAR(r->f.average() * std::abs(r->wi.z) / r->pdf, 1.0f, 1e-4f);
        auto t = m->sample(kUv, wo, f + 0.5f * (1 - f), Vec2(0.5f, 0.5f));
        if (f >= 1) {  // total internal reflection from inside: always a reflection
            ASSERT_TRUE(t);
            EXPECT_GT(t->wi.z * wo.z, 0);
            EXPECT_EQ(t->pdf, 1.0f);
            continue;
        }
        ASSERT_TRUE(t);
        EXPECT_NEAR(r->pdf + t->pdf, 1.0f, 1e-6f);
        EXPECT_LT(t->wi.z * wo.z, 0);
        float etap = cosO > 0 ? eta : 1 / eta;
        EXPECT_NEAR(t->eta, etap, 1e-6f);
        // Snell: sin_o = etap sin_t, same azimuth plane (wi opposite in x, y).
        float sinO = std::sqrt(1 - cosO * cosO), sinT = std::sqrt(1 - t->wi.z * t->wi.z);
        EXPECT_NEAR(sinO, etap * sinT, 1e-5f);
        EXPECT_NEAR(t->f.average() * std::abs(t->wi.z) / t->pdf, 1 / (etap * etap), 1e-4f);
    }
    // The stochastic choice: fraction of reflections ~ F (binomial, 5 sigma).
    Vec3 wo = direction(0.3f, 0.1f);
    float f = frDielectric(0.3f, eta);
    Rng rng(9);
    int n = 100000, reflected = 0;
    for (int i = 0; i < n; ++i) {
        auto s = m->sample(kUv, wo, rng.nextFloat(), rng.next2D());
        ASSERT_TRUE(s);
        reflected += s->wi.z > 0;
    }
    EXPECT_NEAR(double(reflected) / n, f, 5 * std::sqrt(f * (1 - f) / n));
}

// Rough glass from outside conserves energy up to the 1/eta^2 radiance scaling; with that
// undone (multiply transmitted weights by eta'^2) the albedo is E[G2/G1] <= 1, near 1.
TEST(MaterialGlass, RoughAlbedoWithoutRadianceScalingNearOne) {
    auto m = glass(0.2f);
    EXPECT_TRUE(m->hasSmoothLobes());
    for (float cosO : {0.9f, 0.5f, -0.9f}) {
        Vec3 wo = direction(cosO, 0.3f);
        Rng rng(13);
        double sum = 0;
        int n = 100000;
        for (int i = 0; i < n; ++i) {
            auto s = m->sample(kUv, wo, rng.nextFloat(), rng.next2D());
            if (!s) continue;
            double w = s->f.average() * std::abs(s->wi.z) / s->pdf;
            sum += w * s->eta * s->eta;
        }
        EXPECT_LE(sum / n, 1.0 + 0.01) << cosO;
        EXPECT_GE(sum / n, 0.9) << cosO;
    }
}

// The bedroom curtains: Kd 1, opacity 0.53: 47% passes straight through (wi = -wo), the rest
// is diffuse reflection on either side; total albedo 1.
TEST(MaterialUber, OpacityPassThrough) {
    auto m = uber(1, 0, 0.53f);
    EXPECT_TRUE(m->isTransmissive());
    EXPECT_TRUE(m->hasSmoothLobes());
    for (float cosO : {0.8f, -0.6f}) {
        Vec3 wo = direction(cosO, 1.1f);
        Rng rng(17);
        int n = 100000, through = 0;
        double weight = 0;
        for (int i = 0; i < n; ++i) {
            auto s = m->sample(kUv, wo, rng.nextFloat(), rng.next2D());
            ASSERT_TRUE(s);
            weight += s->f.average() * std::abs(s->wi.z) / s->pdf;
            if (s->specular) {
                ++through;
                EXPECT_NEAR(distance(s->wi, -wo), 0.0f, 1e-6f);
            } else {
                EXPECT_GT(s->wi.z * wo.z, 0);  // reflection on wo's side
            }
        }
        EXPECT_NEAR(weight / n, 1.0, 1e-3);
        EXPECT_NEAR(double(through) / n, 0.47, 5 * std::sqrt(0.47 * 0.53 / n));
        EXPECT_NEAR(m->eval(kUv, wo, direction(cosO > 0 ? 0.5f : -0.5f, 2)).average(),
                    0.53f * kInvPi, 1e-5f);
    }
    EXPECT_FALSE(uber(0.5f, 0.5f, 1)->isTransmissive());
}

TEST(MaterialMirror, ReflectsKr) {
    auto m = std::make_shared<MirrorMaterial>(grey(0.9f));
    EXPECT_FALSE(m->hasSmoothLobes());
    Vec3 wo = direction(0.6f, 0.5f);
    auto s = m->sample(kUv, wo, 0.3f, Vec2(0.1f, 0.2f));
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->specular);
    EXPECT_NEAR(distance(s->wi, Vec3(-wo.x, -wo.y, wo.z)), 0.0f, 1e-6f);
    EXPECT_NEAR(s->f.average() * s->wi.z / s->pdf, 0.9f, 1e-5f);
    EXPECT_TRUE(m->eval(kUv, wo, s->wi).isBlack());
    EXPECT_EQ(m->pdf(kUv, wo, s->wi), 0);
}

// Roughness below the smooth threshold turns GGX lobes into mirrors with the same Fresnel.
TEST(MaterialMetal, TinyRoughnessIsSpecularAndFresnelWeighted) {
    auto m = metal(1e-4f);
    EXPECT_FALSE(m->hasSmoothLobes());
    Vec3 wo = direction(0.5f, 0.0f);
    auto s = m->sample(kUv, wo, 0.5f, Vec2(0.4f, 0.6f));
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->specular);
    Color f = frConductor(0.5f, Color(0.200438f, 0.924033f, 1.10221f),
                          Color(3.91295f, 2.45285f, 2.14219f));
    Color w = s->f * (std::abs(s->wi.z) / s->pdf);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(w[c], f[c], 1e-5f);
    // Copper reflects red most.
    EXPECT_GT(f.r, f.b);
}

TEST(MaterialPlastic, SmoothCoatMixesDeltaAndDiffuse) {
    auto m = plastic(0.5f, 0.5f, 0.0f);
    EXPECT_TRUE(m->hasSmoothLobes());
    Vec3 wo = direction(0.7f, 0.3f);
    Rng rng(21);
    int specular = 0;
    for (int i = 0; i < 10000; ++i) {
        auto s = m->sample(kUv, wo, rng.nextFloat(), rng.next2D());
        ASSERT_TRUE(s);
        if (s->specular) {
            ++specular;
            // A delta sample reports its own weight, not the diffuse lobe's value.
            EXPECT_NEAR(s->f.average() * s->wi.z / s->pdf,
                        0.5f * frDielectric(0.7f, 1.5f) / (s->pdf), 1e-4f);
        }
    }
    EXPECT_GT(specular, 0);
    EXPECT_LT(specular, 10000);
}

// Fresnel sanity: normal incidence ((eta-1)/(eta+1))^2, grazing 1, TIR from inside.
TEST(MaterialFresnel, DielectricLimits) {
    EXPECT_NEAR(frDielectric(1, 1.5f), 0.04f, 1e-6f);
    EXPECT_NEAR(frDielectric(1e-6f, 1.5f), 1.0f, 1e-4f);
    EXPECT_EQ(frDielectric(-0.2f, 1.5f), 1.0f);  // sin_t > 1 inside glass
    EXPECT_NEAR(frDielectric(-1, 1.5f), 0.04f, 1e-6f);
    Color c = frConductor(1, Color(1.5f), Color(0));  // k = 0: a dielectric
    EXPECT_NEAR(c.r, 0.04f, 1e-5f);
}

TEST(Material, LobesEvaluateAsEvalDoes) {
    // Instant radiosity builds a glossy pixel's lobes once and evaluates them for every VPL:
    // they must give eval's value exactly, at the uv they were built for (a checkerboard
    // kd tells two uvs apart). A mix of materials is not one set of lobes and says so.
    UvMapping tiles;
    tiles.su = tiles.sv = 4;
    auto checker = std::make_shared<CheckerboardTexture<Color>>(
        grey(0.9f), rgb(Color(0.1f, 0.5f, 0.2f)), tiles);
    std::vector<Case> cases = smoothCases();
    cases.push_back({"textured substrate",
                     std::make_shared<SubstrateMaterial>(checker, grey(0.3f), rough(0.2f))});
    cases.push_back({"mirror", std::make_shared<MirrorMaterial>(grey(0.9f))});
    Rng rng(5);
    for (const Case& c : cases) {
        for (Vec2 uv : {Vec2(0.1f, 0.1f), Vec2(0.3f, 0.1f)}) {
            for (Vec3 wo : outgoing(c.bothSides)) {
                LobeMix mix(!c.material->isTransmissive());
                ASSERT_TRUE(c.material->lobes(uv, wo, &mix)) << c.name;
                for (int i = 0; i < 50; ++i) {
                    Vec3 wi = sampleUniformSphere(rng.next2D());
                    Color expected = c.material->eval(uv, wo, wi), got = mix.eval(wo, wi);
                    for (int k = 0; k < 3; ++k) ASSERT_EQ(got[k], expected[k]) << c.name;
                }
            }
        }
    }
    MixMaterial blend(matte(0.5f), substrate(0.5f, 0.5f, 0.1f, 0.1f), grey(0.5f));
    LobeMix mix(true);
    EXPECT_FALSE(blend.lobes(kUv, direction(0.8f, 0.3f), &mix));
}

TEST(Material, BatchedLobesEvaluateAsEvalDoes) {
    // Instant radiosity evaluates a pixel's lobes for a batch of VPL directions in lanes
    // (LobeMix::evalBatch): each direction's value is eval's, up to the rounding of another
    // order of operations. Directions cover the sphere (below the surface, grazing, the
    // mirror direction), so every branch of the scalar code is met.
    std::vector<Case> cases = smoothCases();
    cases.push_back({"plastic smooth", plastic(0.5f, 0.5f, 0.0f)});
    cases.push_back({"mirror", std::make_shared<MirrorMaterial>(grey(0.9f))});
    Rng rng(9);
    constexpr int n = 4 * kBsdfLanes;
    float x[n], y[n], z[n], r[n], g[n], b[n];
    for (const Case& c : cases) {
        for (Vec3 wo : outgoing(c.bothSides)) {
            LobeMix mix(!c.material->isTransmissive());
            ASSERT_TRUE(c.material->lobes(kUv, wo, &mix)) << c.name;
            for (int k = 0; k < n; ++k) {
                Vec3 wi = sampleUniformSphere(rng.next2D());
                if (k == 0) wi = Vec3(-wo.x, -wo.y, wo.z);  // the mirror direction
                if (k == 1) wi = normalize(Vec3(wi.x, wi.y, 0.0f));  // grazing
                x[k] = wi.x, y[k] = wi.y, z[k] = wi.z;
                r[k] = g[k] = b[k] = -1.0f;  // overwritten
            }
            mix.evalBatch(wo, DirectionBatch{x, y, z, n}, ColorBatch{r, g, b});
            for (int k = 0; k < n; ++k) {
                const Color expected = mix.eval(wo, Vec3(x[k], y[k], z[k]));
                const Color got(r[k], g[k], b[k]);
                for (int ch = 0; ch < 3; ++ch)
                    ASSERT_NEAR(got[ch], expected[ch], 1e-5f * std::max(1.0f, expected[ch]))
                        << c.name << " direction " << k << " channel " << ch;
            }
        }
    }
}

TEST(Material, LambertianAlbedoIsWhatEvalReturns) {
    // Instant radiosity shades pairs of Lambertian surfaces from the albedo alone: it must be
    // exactly the non-delta part of eval, and only claimed where the BSDF is Lambertian.
    struct Expect {
        std::shared_ptr<const Material> m;
        bool lambertian;
    };
    const Expect cases[] = {{matte(0.8f), true},          {matte(0.8f, 20), false},
                            {uber(1, 0, 0.53f), true},    {uber(0.4f, 0.4f, 1), false},
                            {substrate(0.5f, 0.04f, 0.1f, 0.1f), false}};
    Rng rng(21);
    for (const Expect& c : cases) {
        Color albedo;
        ASSERT_EQ(c.m->lambertian(Vec2(0.3f, 0.6f), &albedo), c.lambertian) << c.m->typeName();
        if (!c.lambertian) continue;
        for (int i = 0; i < 100; ++i) {
            Vec3 wo = sampleCosineHemisphere(rng.next2D()), wi = sampleCosineHemisphere(rng.next2D());
            Color f = c.m->eval(Vec2(0.3f, 0.6f), wo, wi);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], albedo[k] * kInvPi, 1e-5f);
        }
    }
}

}  // namespace
}  // namespace viscache
