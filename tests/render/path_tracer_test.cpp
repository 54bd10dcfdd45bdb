#include "viscache/render/path_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/film_helpers.h"
#include "support/params.h"
#include "support/scene_factories.h"
#include "viscache/render/progressive.h"
#include "viscache/render/visibility.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/load_context.h"
#include "viscache/scene/material_factory.h"

namespace viscache {
namespace {

struct Estimate {
    double mean = 0, standardError = 0;
};

/// Mean luminance-free (green channel) estimate over `n` camera samples and its standard error.
Estimate estimate(const PathTracer& pt, const PerspectiveCamera& cam, int n, uint64_t seed) {
    double sum = 0, sumSq = 0;
    for (int i = 0; i < n; ++i) {
        Rng rng(hashSeed(seed, uint64_t(i)));
        Vec2 u = rng.next2D();
        double v = pt.samplePixel(u.x * cam.width(), u.y * cam.height(), rng).g;
        sum += v;
        sumSq += v * v;
    }
    Estimate e;
    e.mean = sum / n;
    e.standardError = std::sqrt(std::max(0.0, sumSq / n - e.mean * e.mean) / n);
    return e;
}

class FurnaceTest : public ::testing::TestWithParam<DirectLighting> {};

// Inside a closed box whose walls all emit Le and reflect with albedo a, radiance along any
// ray is Le * (1 + a + ... + a^D) for D bounces: each bounce adds one more reflection of the
// uniform emission. Exercises NEE, BSDF sampling, their MIS weights and Russian roulette.
void expectFurnaceSeries(const PathTracerSettings& s, uint64_t seed, const std::string& what) {
    const float albedo = 0.5f, Le = 1.0f;
    Scene scene = test::makeFurnaceBox(albedo, Le);
    EmbreeScene accel(scene);
    PerspectiveCamera cam(scene.camera, 16, 16);
    PathTracer pt(accel, cam, s);
    double expected = 0;
    for (int k = 0; k <= s.maxDepth; ++k) expected += Le * std::pow(albedo, k);
    Estimate e = estimate(pt, cam, 20000, seed);
    // 5 standard errors, plus float round-off.
    EXPECT_NEAR(e.mean, expected, 5 * e.standardError + 1e-4) << what;
}

TEST_P(FurnaceTest, MatchesTheGeometricSeries) {
    for (int depth : {0, 1, 5}) {
        PathTracerSettings s;
        s.maxDepth = depth;
        s.direct = GetParam();
        expectFurnaceSeries(s, 17, "max depth " + std::to_string(depth));
    }
}

// Splitting shares a path's throughput among its continuations: the furnace's series holds
// wherever the path splits, the camera vertex included, and Russian roulette after it.
TEST(PathTracer, SplitPathsMatchTheFurnaceSeries) {
    for (int bounce : {1, 2, 4}) {
        PathTracerSettings s;
        s.maxDepth = 6;
        s.splitCount = 3;
        s.splitBounce = bounce;
        expectFurnaceSeries(s, 23, "split at bounce " + std::to_string(bounce));
    }
}

INSTANTIATE_TEST_SUITE_P(AllStrategies, FurnaceTest,
                         ::testing::Values(DirectLighting::kMis, DirectLighting::kLightOnly,
                                           DirectLighting::kBsdfOnly));

Film render(const Scene& scene, const EmbreeScene& accel, DirectLighting direct, int spp,
            uint64_t seed, int size) {
    PerspectiveCamera cam(scene.camera, size, size);
    PathTracerSettings s;
    s.maxDepth = 5;
    s.direct = direct;
    PathTracer pt(accel, cam, s);
    return test::renderPasses(pt, size, size, spp, seed);
}

using test::rmseBetween;

TEST(PathTracer, SameSeedGivesTheSameImage) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    Film a = render(scene, accel, DirectLighting::kMis, 3, 5, 24);
    Film b = render(scene, accel, DirectLighting::kMis, 3, 5, 24);
    Film c = render(scene, accel, DirectLighting::kMis, 3, 6, 24);
    EXPECT_EQ(rmseBetween(a, b), 0.0);
    EXPECT_GT(rmseBetween(a, c), 0.0);
}

// With and without MIS (and with BSDF sampling alone) the estimators are unbiased for the
// same integral: their difference is noise only, so it shrinks like 1/sqrt(spp).
TEST(PathTracer, DirectLightingStrategiesConvergeToTheSameImage) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    for (DirectLighting other : {DirectLighting::kLightOnly, DirectLighting::kBsdfOnly}) {
        double d16 = rmseBetween(render(scene, accel, DirectLighting::kMis, 16, 1, 32),
                                 render(scene, accel, other, 16, 2, 32));
        double d256 = rmseBetween(render(scene, accel, DirectLighting::kMis, 256, 3, 32),
                                  render(scene, accel, other, 256, 4, 32));
        // Pure noise would give d256 = d16 / 4; a bias would keep d256 near d16.
        EXPECT_LT(d256, 0.4 * d16) << "strategy " << int(other);
    }
}

Film renderSplit(const Scene& scene, const EmbreeScene& accel, int splitCount, int spp,
                 uint64_t seed, int size) {
    PerspectiveCamera cam(scene.camera, size, size);
    PathTracerSettings s;
    s.maxDepth = 5;
    s.splitCount = splitCount;
    s.splitBounce = 2;
    PathTracer pt(accel, cam, s);
    return test::renderPasses(pt, size, size, spp, seed);
}

// Split and unsplit paths estimate the same image: their difference is noise, which
// shrinks like 1/sqrt(spp). (What splitting buys, less noise per second where the later
// bounces are cheap, is measured by `compare`, not here.)
TEST(PathTracer, SplitPathsConvergeToTheUnsplitImage) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    double d16 = rmseBetween(renderSplit(scene, accel, 1, 16, 1, 32),
                             renderSplit(scene, accel, 4, 16, 2, 32));
    double d256 = rmseBetween(renderSplit(scene, accel, 1, 256, 3, 32),
                              renderSplit(scene, accel, 4, 256, 4, 32));
    // Pure noise would give d256 = d16 / 4; a bias would keep d256 near d16.
    EXPECT_LT(d256, 0.4 * d16);
}

// So do paths whose count is chosen as the render goes (from the passes before; between
// whole counts at random): any count has the same expectation.
TEST(PathTracer, AutomaticallySplitPathsConvergeToTheUnsplitImage) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    const int automatic = PathTracerSettings::kAutoSplit;
    double d16 = rmseBetween(renderSplit(scene, accel, 1, 16, 1, 32),
                             renderSplit(scene, accel, automatic, 16, 2, 32));
    double d256 = rmseBetween(renderSplit(scene, accel, 1, 256, 3, 32),
                              renderSplit(scene, accel, automatic, 256, 4, 32));
    EXPECT_LT(d256, 0.4 * d16);
}

/// Exact rays that note the queries a path tracer asks, call by call: each nextVertices and
/// lightVisibilities call of a batch is one round of its paths.
class RecordingVisibility : public ExactVisibility {
public:
    using ExactVisibility::ExactVisibility;
    void nextVertices(const ExtensionQuery* queries, size_t count, SurfaceHit* hits,
                      bool* found) const override {
        extensions.emplace_back(queries, queries + count);
        ExactVisibility::nextVertices(queries, count, hits, found);
    }
    void lightVisibilities(const ShadowQuery* queries, size_t count,
                           float* visibility) const override {
        shadows.emplace_back(queries, queries + count);
        ExactVisibility::lightVisibilities(queries, count, visibility);
    }
    mutable std::vector<std::vector<ExtensionQuery>> extensions;
    mutable std::vector<std::vector<ShadowQuery>> shadows;
};

/// The Cornell box with its tall block a mirror.
Scene cornellBoxWithAMirror() {
    Scene scene = makeCornellBox();
    ParamSet params;
    params.add(test::numberParam("rgb", "Kr", {0.9, 0.9, 0.9}));
    scene.materials.push_back(makeMaterial("mirror", params, NamedTextures{}, LoadContext{}));
    EXPECT_EQ(scene.meshes[4].name, "cornell:tall block");
    scene.meshes[4].materialId = uint32_t(scene.materials.size() - 1);
    return scene;
}

/// One batch of camera samples, a pixel's centre each, through `pt`; their number.
size_t traceOneBatch(const PathTracer& pt, int size) {
    std::vector<Vec2> raster;
    std::vector<Rng> rngs;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            raster.emplace_back(x + 0.5f, y + 0.5f);
            rngs.emplace_back(hashSeed(5, uint64_t(raster.size())));
        }
    std::vector<Color> out(raster.size());
    pt.sampleBatch(raster.data(), raster.size(), rngs.data(), out.data());
    return raster.size();
}

TEST(PathTracer, QueriesCountNoBounceOffAMirror) {
    // A backend learns from ExtensionQuery::bounce and ShadowQuery::bounce where a path
    // stands (the cache: which bounces it answers, and which it checks); a surface seen in a
    // mirror stands where one seen from the camera does. The Cornell box with its tall block
    // a mirror, one batch of camera samples.
    Scene scene = cornellBoxWithAMirror();
    EmbreeScene accel(scene);
    const int size = 32;
    PerspectiveCamera camera(scene.camera, size, size);
    PathTracerSettings settings;
    settings.maxDepth = 4;
    RecordingVisibility backend(accel);
    PathTracer pt(accel, camera, settings, &backend);
    traceOneBatch(pt, size);
    ASSERT_GE(backend.extensions.size(), 3u);
    ASSERT_GE(backend.shadows.size(), 2u);
    for (const ExtensionQuery& q : backend.extensions[0]) EXPECT_EQ(q.bounce, 0);
    // From the camera's hits: the mirror's reflections are a camera's rays again.
    int reflected = 0;
    for (const ExtensionQuery& q : backend.extensions[1]) {
        EXPECT_EQ(q.bounce, q.specular ? 0 : 1);
        reflected += q.specular;
    }
    EXPECT_GT(reflected, 0);
    // Past them, what the mirror showed goes on as a camera's hit: a first bounce, and light
    // samples as at a camera hit.
    int fromReflections = 0;
    for (const ExtensionQuery& q : backend.extensions[2])
        fromReflections += !q.specular && q.bounce == 1;
    EXPECT_GT(fromReflections, 0);
    for (const ShadowQuery& q : backend.shadows[0]) EXPECT_EQ(q.bounce, 0);
    int litInTheMirror = 0;
    for (const ShadowQuery& q : backend.shadows[1]) litInTheMirror += q.bounce == 0;
    EXPECT_GT(litInTheMirror, 0);
}

// A path splits where its next ray is the bounce the backend is told is splitBounce (the
// cache's first unchecked one), also where a mirror came first, and only once.
TEST(PathTracer, PathsSplitOncePastAMirrorWhereTheBackendSeesTheSplitBounce) {
    Scene scene = cornellBoxWithAMirror();
    EmbreeScene accel(scene);
    const int size = 32;
    PerspectiveCamera camera(scene.camera, size, size);
    struct Counts {
        size_t reflected = 0, firstBounces = 0, splitBounces = 0;
    };
    auto countQueries = [&](int splitCount) {
        PathTracerSettings settings;
        settings.maxDepth = 6;
        settings.splitCount = splitCount;
        settings.splitBounce = 2;
        RecordingVisibility backend(accel);
        PathTracer pt(accel, camera, settings, &backend);
        traceOneBatch(pt, size);
        Counts c;
        for (const auto& round : backend.extensions)
            for (const ExtensionQuery& q : round) {
                c.reflected += q.specular && q.bounce == 0;
                if (q.specular) continue;
                c.firstBounces += q.bounce == 1;
                c.splitBounces += q.bounce == 2;
            }
        return c;
    };
    const Counts unsplit = countQueries(1), split = countQueries(2);
    EXPECT_GT(split.reflected, 0u);
    // The same first bounces (the first continuation draws the path's own samples):
    // splitting at the true depth 2 doubled those of what the mirror shows.
    EXPECT_EQ(split.firstBounces, unsplit.firstBounces);
    // Then two continuations from most of them, and never more than two.
    EXPECT_GT(split.splitBounces, unsplit.splitBounces * 13 / 10);
    EXPECT_LE(split.splitBounces, 2 * split.firstBounces);
}

TEST(PathTracer, BuiltInCornellBoxHasTheRedWallOnTheLeft) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    Film film = render(scene, accel, DirectLighting::kMis, 8, 1, 32);
    Color left, right;
    for (int y = 8; y < 24; ++y) {
        left += film.pixel(1, y);
        right += film.pixel(30, y);
    }
    EXPECT_GT(left.r, 2 * left.g);
    EXPECT_GT(right.g, 2 * right.r);
}

}  // namespace
}  // namespace viscache
