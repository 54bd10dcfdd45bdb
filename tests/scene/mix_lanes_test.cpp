// The BSDFs of many shading points in lanes (mix_lanes.h) against the lobes' own scalar eval
// and pdf, which the lanes must reproduce bit for bit: a path tracer renders the same image
// whichever of the two evaluated a vertex.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <vector>

#include "support/bsdf_test_util.h"
#include "support/highway_targets.h"
#include "viscache/scene/dielectric_bxdf.h"
#include "viscache/scene/diffuse_bxdf.h"
#include "viscache/scene/fresnel_blend_bxdf.h"
#include "viscache/scene/lobe_mix.h"
#include "viscache/scene/microfacet_bxdf.h"
#include "viscache/scene/specular_bxdf.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

using test::direction;

Color randomColor(Rng& rng) { return Color(rng.nextFloat(), rng.nextFloat(), rng.nextFloat()); }

/// Builds one shading point's mix from random parameters: the kinds are fixed by the
/// builder, the values differ from lane to lane as textures make them.
using MixBuilder = std::function<void(LobeMix&, Rng&)>;

TrowbridgeReitz randomDistribution(Rng& rng) {
    return TrowbridgeReitz(0.002f + rng.nextFloat(), 0.002f + rng.nextFloat());
}

std::vector<std::pair<const char*, MixBuilder>> mixKinds() {
    return {
        {"lambert", [](LobeMix& m, Rng& r) { m.add<LambertBxdf>(0.5f, randomColor(r)); }},
        {"oren-nayar",
         [](LobeMix& m, Rng& r) {
             m.add<OrenNayarBxdf>(0.5f, randomColor(r), 40 * r.nextFloat());
         }},
        {"fresnel-blend",
         [](LobeMix& m, Rng& r) {
             m.add<FresnelBlendBxdf>(1.0f, randomColor(r), randomColor(r), randomDistribution(r));
         }},
        {"plastic (lambert + dielectric microfacet)",
         [](LobeMix& m, Rng& r) {
             m.add<LambertBxdf>(0.3f + r.nextFloat(), randomColor(r));
             m.add<MicrofacetReflectionBxdf>(0.2f + r.nextFloat(), randomColor(r),
                                             randomDistribution(r),
                                             Fresnel::dielectric(1.2f + r.nextFloat()));
         }},
        {"metal (conductor microfacet)",
         [](LobeMix& m, Rng& r) {
             m.add<MicrofacetReflectionBxdf>(
                 1.0f, Color(1), randomDistribution(r),
                 Fresnel::conductor(randomColor(r) * 2.0f, randomColor(r) * 4.0f));
         }},
        {"uber (no-Fresnel microfacet, lambert, mirror)",
         [](LobeMix& m, Rng& r) {
             m.add<MicrofacetReflectionBxdf>(0.4f, randomColor(r), randomDistribution(r),
                                             Fresnel::none());
             m.add<LambertBxdf>(0.6f, randomColor(r));
             m.add<SpecularReflectionBxdf>(0.3f, randomColor(r), Fresnel::dielectric(1.5f));
         }},
    };
}

/// Directions on both sides of the surface, grazing ones and wo == -wi's mirror included.
Vec3 randomDirection(Rng& rng) {
    const float u = rng.nextFloat();
    if (u < 0.05f) return direction(0.0f, 2 * kPi * rng.nextFloat());
    if (u < 0.1f) return direction(1.0f, 0.0f);
    return direction(2 * rng.nextFloat() - 1, 2 * kPi * rng.nextFloat());
}

TEST(MixLanes, GiveTheBitsOfTheScalarEvalAndPdf) {
    test::onEveryTarget([] {
        Rng rng(7);
        for (const auto& [name, build] : mixKinds()) {
            for (int batch = 0; batch < 200; ++batch) {
                std::vector<std::unique_ptr<LobeMix>> mixes;
                MixLanes lanes{};
                const int count = 1 + int(rng.nextFloat() * kMixLanes);
                for (int lane = 0; lane < count; ++lane) {
                    mixes.push_back(std::make_unique<LobeMix>(true));
                    build(*mixes.back(), rng);
                    const uint32_t signature = mixes.back()->laneSignature();
                    ASSERT_NE(signature, 0u) << name;
                    if (lane == 0) lanes.signature = signature;
                    ASSERT_EQ(signature, lanes.signature) << name;
                    mixes.back()->packLane(lanes, lane);
                    Vec3 wo = randomDirection(rng), wi = randomDirection(rng);
                    if (lane % 5 == 1)
                        wi = Vec3(-wo.x, -wo.y, wo.z);  // the half vector straight up
                    if (lane % 7 == 2) wi = -wo;        // no half vector
                    for (int c = 0; c < 3; ++c) {
                        lanes.wo[c][lane] = wo[c];
                        lanes.wi[c][lane] = wi[c];
                    }
                }
                float f[3][kMixLanes], pdf[kMixLanes];
                evalMixLanes(lanes, f[0], f[1], f[2], pdf);
                for (int lane = 0; lane < count; ++lane) {
                    const Vec3 wo(lanes.wo[0][lane], lanes.wo[1][lane], lanes.wo[2][lane]);
                    const Vec3 wi(lanes.wi[0][lane], lanes.wi[1][lane], lanes.wi[2][lane]);
                    const Color expected = mixes[lane]->eval(wo, wi);
                    for (int c = 0; c < 3; ++c)
                        EXPECT_EQ(f[c][lane], expected[c])
                            << name << " lane " << lane << " channel " << c;
                    EXPECT_EQ(pdf[lane], mixes[lane]->pdf(wo, wi)) << name << " lane " << lane;
                }
            }
        }
    });
}

// The directions drawn in lanes are the lobes' own (whose distributions the BSDF tests check
// against their pdfs), up to the rounding of sine and cosine: Highway's within 3 ulp against
// the C library's, which moves a unit direction by a few 1e-7, more where the GGX
// construction divides by a small length. A wrong branch or formula moves it by far more.
TEST(MixLanes, DrawTheScalarLobesDirections) {
    test::onEveryTarget([] {
        Rng rng(11);
        int compared = 0, rejected = 0;
        for (int batch = 0; batch < 400; ++batch) {
            const LaneDirection kind = batch % 2 ? LaneDirection::kVisible : LaneDirection::kCosine;
            DirectionLanes lanes{};
            std::vector<std::unique_ptr<LobeMix>> mixes;
            for (int lane = 0; lane < kMixLanes; ++lane) {
                const float ax = 0.002f + rng.nextFloat(), ay = 0.002f + rng.nextFloat();
                mixes.push_back(std::make_unique<LobeMix>(true));
                if (kind == LaneDirection::kCosine)
                    mixes.back()->add<LambertBxdf>(1.0f, Color(0.5f));
                else
                    mixes.back()->add<MicrofacetReflectionBxdf>(
                        1.0f, Color(0.5f), TrowbridgeReitz(ax, ay), Fresnel::none());
                Vec3 wo = randomDirection(rng);
                wo.z = std::max(std::abs(wo.z), 1e-3f);
                wo = normalize(wo);
                const Vec2 u(rng.nextFloat(), rng.nextFloat());
                lanes.u[0][lane] = lane == 3 ? 0.5f : u.x;  // the disk's centre
                lanes.u[1][lane] = lane == 3 ? 0.5f : u.y;
                for (int c = 0; c < 3; ++c) lanes.wo[c][lane] = wo[c];
                lanes.alphaX[lane] = ax;
                lanes.alphaY[lane] = ay;
            }
            float wi[3][kMixLanes], valid[kMixLanes];
            sampleDirectionLanes(kind, lanes, wi[0], wi[1], wi[2], valid);
            for (int lane = 0; lane < kMixLanes; ++lane) {
                const Vec3 wo(lanes.wo[0][lane], lanes.wo[1][lane], lanes.wo[2][lane]);
                const Vec2 u(lanes.u[0][lane], lanes.u[1][lane]);
                float alphaX = 0, alphaY = 0;
                float uc = 0;
                const LobeMix& mix = *mixes[lane];
                ASSERT_EQ(mix.lobe(mix.chooseLobe(0.3f, &uc)).laneDirection(uc, &alphaX, &alphaY),
                          kind);
                bool needsValue = false;
                const auto expected = mix.sampleDirection(wo, 0.3f, u, &needsValue);
                // Where the direction is within rounding of the horizon, either may reject it.
                if (std::abs(expected ? expected->wi.z : wi[2][lane]) < 1e-4f) continue;
                if (!expected) {
                    ++rejected;
                    EXPECT_EQ(valid[lane], 0.0f) << "lane " << lane;
                    continue;
                }
                ASSERT_EQ(valid[lane], 1.0f) << "lane " << lane;
                const Vec3 got(wi[0][lane], wi[1][lane], wi[2][lane]);
                EXPECT_LT(length(got - expected->wi), 2e-5f)
                    << "lane " << lane << " kind " << int(kind);
                ++compared;
            }
        }
        EXPECT_GT(compared, 5000);
        EXPECT_GT(rejected, 10);  // grazing views reflect below the surface
    });
}

// FresnelBlend draws its diffuse half by the cosine and its glossy half from GGX's visible
// normals, with its own alphas: the lobe number it gets from the mix decides which.
TEST(MixLanes, FresnelBlendDrawsEachHalfByItsKernel) {
    LobeMix mix(true);
    mix.add<FresnelBlendBxdf>(1.0f, Color(0.5f), Color(0.04f), TrowbridgeReitz(0.2f, 0.3f));
    float alphaX = 0, alphaY = 0, uc = 0;
    EXPECT_EQ(mix.lobe(mix.chooseLobe(0.25f, &uc)).laneDirection(uc, &alphaX, &alphaY),
              LaneDirection::kCosine);
    EXPECT_EQ(mix.lobe(mix.chooseLobe(0.75f, &uc)).laneDirection(uc, &alphaX, &alphaY),
              LaneDirection::kVisible);
    EXPECT_EQ(alphaX, 0.2f);
    EXPECT_EQ(alphaY, 0.3f);
}

TEST(MixLanes, LeaveTransmissionAndLobesWithoutKernelsToTheScalarCode) {
    LobeMix transmissive(false);
    transmissive.add<LambertBxdf>(1.0f, Color(0.5f));
    EXPECT_EQ(transmissive.laneSignature(), 0u);

    LobeMix rough(true);
    rough.add<LambertBxdf>(1.0f, Color(0.5f));
    rough.add<DielectricBxdf>(1.0f, Color(1), Color(1), 1.5f, TrowbridgeReitz(0.3f, 0.3f), false);
    EXPECT_EQ(rough.laneSignature(), 0u);

    // Different kinds, or the same kinds in another order, are different groups.
    LobeMix a(true), b(true);
    a.add<LambertBxdf>(1.0f, Color(0.5f));
    a.add<MicrofacetReflectionBxdf>(1.0f, Color(1), TrowbridgeReitz(0.3f, 0.3f), Fresnel::none());
    b.add<MicrofacetReflectionBxdf>(1.0f, Color(1), TrowbridgeReitz(0.3f, 0.3f), Fresnel::none());
    b.add<LambertBxdf>(1.0f, Color(0.5f));
    EXPECT_NE(a.laneSignature(), 0u);
    EXPECT_NE(a.laneSignature(), b.laneSignature());
}

}  // namespace
}  // namespace viscache
