// The GGX distribution itself: normalisation of D and of the visible-normal density, and
// Smith's G1 against its definition (the projected area of visible microfacets).
#include <gtest/gtest.h>

#include "support/bsdf_test_util.h"
#include "viscache/scene/microfacet.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

using test::direction;

// Tolerances: 5 standard errors of 4 jittered-stratified repeats plus 2e-3 for the peaks.
TEST(MicrofacetGgx, ProjectedDistributionIntegratesToOne) {
    for (auto [ax, ay] : {std::pair{0.1f, 0.1f}, {0.4f, 0.4f}, {0.15f, 0.6f}, {1.0f, 1.0f}}) {
        TrowbridgeReitz d(ax, ay);
        auto e = test::integrateSphere([&](Vec3 wm) { return d.d(wm) * std::max(0.0f, wm.z); },
                                       1000, 400);
        EXPECT_NEAR(e.mean, 1.0, 5 * e.stderror + 2e-3) << ax << " " << ay;
    }
}

// The visible normal density integrates to 1 for every view, which holds only if G1 matches
// D: 1/G1(w) = integral of max(0, w.wm) D(wm) dwm / w.z (Heitz 2014).
TEST(MicrofacetGgx, VisibleNormalDensityIntegratesToOne) {
    for (auto [ax, ay] : {std::pair{0.1f, 0.1f}, {0.5f, 0.5f}, {0.15f, 0.6f}})
        for (Vec3 w : {direction(1, 0), direction(0.5f, 0.4f), direction(0.1f, 2.0f),
                       direction(-0.6f, 1.0f)}) {
            TrowbridgeReitz d(ax, ay);
            auto e = test::integrateSphere([&](Vec3 wm) { return d.visibleD(w, wm); }, 1000, 400);
            EXPECT_NEAR(e.mean, 1.0, 5 * e.stderror + 3e-3) << ax << " " << ay << " " << w.z;
        }
}

TEST(MicrofacetGgx, SamplesAreUnitUpperAndVisible) {
    TrowbridgeReitz d(0.3f, 0.7f);
    Rng rng(2);
    for (int i = 0; i < 10000; ++i) {
        Vec3 w = direction(2 * rng.nextFloat() - 1, 2 * kPi * rng.nextFloat());
        Vec3 wm = d.sampleVisible(w, rng.next2D());
        EXPECT_NEAR(length(wm), 1.0f, 1e-5f);
        EXPECT_GT(wm.z, 0);
        EXPECT_GE(dot(w.z < 0 ? -w : w, wm), -1e-5f);
    }
}

TEST(MicrofacetGgx, RoughnessRemapAndLimits) {
    // pbrt-v3's polynomial in x = ln(roughness): 0.1 -> 0.4618, 0.5 -> 1.1308 (values of
    // the polynomial computed by hand), clamped below at roughness 1e-3.
    EXPECT_NEAR(TrowbridgeReitz::roughnessToAlpha(0.1f), 0.4618f, 1e-3f);
    EXPECT_NEAR(TrowbridgeReitz::roughnessToAlpha(0.5f), 1.1308f, 1e-3f);
    EXPECT_GT(TrowbridgeReitz::roughnessToAlpha(0.0f), TrowbridgeReitz::kSmoothAlpha);
    TrowbridgeReitz tiny(0, 0);
    EXPECT_EQ(tiny.alphaX(), TrowbridgeReitz::kMinAlpha);
    EXPECT_TRUE(std::isfinite(tiny.d(Vec3(0, 0, 1))));
    EXPECT_EQ(tiny.g1(Vec3(1, 0, 0)), 0.0f);  // grazing: fully masked, no NaN
    EXPECT_EQ(TrowbridgeReitz(0.3f, 0.3f).g1(Vec3(0, 0, 1)), 1.0f);
}

}  // namespace
}  // namespace viscache
