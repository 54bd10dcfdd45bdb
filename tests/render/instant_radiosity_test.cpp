#include "viscache/render/instant_radiosity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/cornell_cache.h"
#include "support/film_helpers.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/analysis/image_metrics.h"
#include "viscache/cache/record_grid.h"
#include "viscache/cache/refinement.h"
#include "viscache/render/film.h"
#include "viscache/render/path_tracer.h"
#include "viscache/render/progressive.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/scene/lights/point_light.h"
#include "viscache/scene/lights/spot_light.h"
#include "viscache/scene/load_context.h"
#include "viscache/scene/material_factory.h"

namespace viscache {
namespace {

Image render(Integrator& integrator, int size, int passes, uint64_t seed) {
    return test::renderPasses(integrator, size, size, passes, seed).toImage();
}

InstantRadiositySettings settings(int vplPaths, int maxDepth, VplVisibility mode,
                                  int mapResolution = 128) {
    InstantRadiositySettings s;
    s.vplPaths = vplPaths;
    s.maxDepth = maxDepth;
    s.visibility = mode;
    s.mapResolution = mapResolution;
    return s;
}

/// Per-channel means of b x b blocks.
Image blockMeans(const Image& image, int b) { return boxDownsample(image, b); }

TEST(InstantRadiosity, ModesAgreeWhenEveryVplIsVisible) {
    // With visibility forced to 1 nothing but the visibility source differs between the
    // modes, and they share VPLs, shading and pixel loops: the images must be identical.
    test::CornellBoxCache c(24, 64, 32, 1);
    std::vector<Image> images;
    for (VplVisibility mode :
         {VplVisibility::kExact, VplVisibility::kShadowMap, VplVisibility::kCache}) {
        InstantRadiositySettings s = settings(50, 3, mode, 32);
        s.assumeVisible = true;
        InstantRadiosity ir(c.accel, c.camera, s, &c.cache, 7);
        images.push_back(render(ir, 24, 2, 3));
    }
    double sum = 0;
    for (const Color& c : images[0].pixels) sum += c.average();
    EXPECT_GT(sum, 0.0);
    for (size_t m = 1; m < images.size(); ++m)
        for (size_t i = 0; i < images[0].pixels.size(); ++i)
            for (int k = 0; k < 3; ++k)
                ASSERT_FLOAT_EQ(images[m].pixels[i][k], images[0].pixels[i][k]) << "mode " << m;
}

TEST(InstantRadiosity, TilesShadeEachPixelAsItWouldBeShadedAlone) {
    // renderPass shades tiles of pixels against each VPL, and in cache mode reuses a record's
    // answers from pixel to pixel and VPL to VPL; samplePixel shades one pixel alone with
    // the same kernel and nothing to reuse. Seeded alike, both must give the same light.
    const int size = 24;
    test::CornellBoxCache c(size, 64, 32, 1);  // few records: VPLs share them
    for (VplVisibility mode :
         {VplVisibility::kExact, VplVisibility::kShadowMap, VplVisibility::kCache}) {
        InstantRadiositySettings s = settings(50, 3, mode, 32);
        InstantRadiosity ir(c.accel, c.camera, s, &c.cache, 7);
        ir.beginPass(0);
        Film film(size, size);
        std::atomic<uint64_t> nonFinite{0};
        const uint64_t seed = 11;
        ASSERT_TRUE(ir.renderPass(0, seed, film, nonFinite));
        film.finishPass();
        const Image tiled = film.toImage();
        double lit = 0.0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                // The per-pixel stream renderPass draws: jitter, then the pixel's samples.
                Rng rng(hashSeed(seed, uint64_t(y) * size + x, 0));
                Vec2 jitter = rng.next2D();
                Color alone = ir.samplePixel(float(x) + jitter.x, float(y) + jitter.y, rng);
                const Color& t = tiled.pixels[size_t(y) * size + x];
                for (int k = 0; k < 3; ++k)
                    ASSERT_NEAR(t[k], alone[k], 1e-5f * std::max(1.0f, std::abs(alone[k])))
                        << toString(mode) << " pixel " << x << "," << y;
                lit += alone.average();
            }
        EXPECT_GT(lit, 0.0) << toString(mode);
    }
}

TEST(InstantRadiosity, CacheUtilityIsEachRecordsNormalisedWeightOverLitPairs) {
    // Cache mode: every pixel-VPL pair with a positive geometry term adds to each of the
    // VPL's records the weight it answered with, normalised over the records that capture
    // the direction (SPEC 5). The expected sums come from the public queries, pair by pair:
    // the VPL's records from a grid of our own over the same cache (the integrator builds
    // one alike before its first frame), their weights from assignedVisibility, the pixel's
    // point from a camera ray of our own (the Cornell box's walls are Lambertian). A VPL
    // that none of its records sees is answered by the pixel's own record instead, where
    // that captures it: then that record earns 1 (InstantRadiositySettings::pixelEnd).
    test::CornellBoxCache c(24, 64, 32, 1);
    InstantRadiosity ir(c.accel, c.camera, settings(50, 3, VplVisibility::kCache, 32), &c.cache, 7);
    ir.beginPass(0);
    c.cache.decayUtility(0.0f);
    const RecordGrid grid(c.cache);
    std::vector<double> expected(c.cache.capacity(), 0.0);
    int fromPixels = 0;  // pairs answered by the pixel's record
    const std::pair<float, float> pixels[] = {{12.5f, 12.5f}, {3.5f, 20.5f}, {20.5f, 6.5f}};
    for (auto [px, py] : pixels) {
        SurfaceHit hit;
        Ray ray = c.camera.generateRay(px, py);
        ASSERT_TRUE(c.accel.intersect(ray, &hit));
        Vec3 ng = dot(ray.dir, hit.ng) > 0 ? -hit.ng : hit.ng;
        Vec3 ns = dot(ray.dir, hit.ng) > 0 ? -hit.ns : hit.ns;
        for (const Vpl& vpl : ir.vpls()) {
            Vec3 d = vpl.p - hit.p;
            if (!(dot(ns, d) > 0 && dot(ng, d) > 0 && dot(vpl.frame.n, d) < 0 &&
                  dot(vpl.ng, d) < 0))
                continue;
            AssignedRecords records = assignRecords(c.cache, &grid, vpl.p, vpl.ng);
            bool seen = records.count == 0;
            for (int i = 0; i < records.count; ++i)
                seen |= recordSees(c.cache, records.slot[i], vpl.p, vpl.ng) >= 0.5f;
            const AssignedRecords own = assignRecords(c.cache, &grid, hit.p, ng);
            if (!seen && own.count > 0 && recordSees(c.cache, own.slot[0], vpl.p, vpl.ng) >= 0) {
                expected[own.slot[0]] += 1.0;
                ++fromPixels;
                continue;
            }
            float normalized[kAssignedRecords];
            assignedVisibility(c.cache, records, hit.p, ng, normalized);
            for (int i = 0; i < records.count; ++i) expected[records.slot[i]] += normalized[i];
        }
        Rng rng(1);
        ir.samplePixel(px, py, rng);
    }
    double total = 0;
    int credited = 0;
    for (uint32_t slot = 0; slot < c.cache.capacity(); ++slot) {
        EXPECT_NEAR(c.cache.utility(slot), expected[slot], 1e-4 * std::max(1.0, expected[slot]))
            << "record " << slot;
        total += expected[slot];
        credited += expected[slot] > 0;
    }
    EXPECT_GT(total, 10.0);
    EXPECT_GT(credited, 3);
    EXPECT_GT(fromPixels, 0);
}

TEST(InstantRadiosity, TilesWithNothingToShadeStayBlack) {
    // Turned around, the Cornell box's camera sees nothing: every tile reaches the shading
    // kernel with no pixel (a case that once indexed empty answer rows). The image is black
    // in every mode.
    test::CornellBoxCache c(16, 64, 32, 1);
    CameraDesc away = c.scene.camera;
    away.cameraToWorld = away.cameraToWorld * Transform::rotate(180.0, Vec3(0, 1, 0));
    PerspectiveCamera camera(away, 16, 16);
    for (VplVisibility mode :
         {VplVisibility::kExact, VplVisibility::kShadowMap, VplVisibility::kCache}) {
        InstantRadiosity ir(c.accel, camera, settings(50, 3, mode, 32), &c.cache, 7);
        Image image = render(ir, 16, 2, 3);
        for (const Color& p : image.pixels) ASSERT_EQ(p.average(), 0.0f) << toString(mode);
        EXPECT_GT(ir.totalVpls(), 0u) << toString(mode);
    }
}

TEST(InstantRadiosity, ReusedRecordAnswersAreTheAnswersAskedAnew) {
    // Cache mode keeps a tile's record answers for the next VPLs that ask the same records;
    // asking every record anew for every VPL must give the same image.
    const int size = 32;
    std::vector<Image> images;
    for (bool reuse : {false, true}) {
        test::CornellBoxCache c(size, 64, 32, 1);  // few records: VPLs share them
        InstantRadiositySettings s;
        s.vplPaths = 100;
        s.maxDepth = 3;
        s.visibility = VplVisibility::kCache;
        s.reuseRecordAnswers = reuse;
        InstantRadiosity ir(c.accel, c.camera, s, &c.cache, 5);
        images.push_back(render(ir, size, 3, 3));
    }
    double sum = 0;
    for (const Color& c : images[0].pixels) sum += c.average();
    EXPECT_GT(sum, 0.0);
    for (size_t i = 0; i < images[0].pixels.size(); ++i)
        for (int k = 0; k < 3; ++k)
            ASSERT_FLOAT_EQ(images[1].pixels[i][k], images[0].pixels[i][k]) << "pixel " << i;
}

TEST(InstantRadiosity, VisibilityModesAgreeWithExactOnTheCornellBox) {
    // The shadow maps and the cache answer what exact rays do, up to their resolution: the
    // accumulated images are close (the boxes' shadows are large against a texel).
    const int size = 32;
    test::CornellBoxCache c(size, 400, 64, 1);
    std::vector<Image> images;
    for (VplVisibility mode :
         {VplVisibility::kExact, VplVisibility::kShadowMap, VplVisibility::kCache}) {
        InstantRadiositySettings s = settings(100, 2, mode, 64);
        InstantRadiosity ir(c.accel, c.camera, s, &c.cache, 5);
        images.push_back(render(ir, size, 4, 3));
    }
    for (size_t m = 1; m < images.size(); ++m) {
        ImageErrors e = compareImages(blockMeans(images[m], 4), blockMeans(images[0], 4));
        EXPECT_LT(e.relMse, 0.01) << toString(VplVisibility(m));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(e.meanImage[k], e.meanReference[k], 0.05 * e.meanReference[k]);
    }
}

TEST(InstantRadiosity, ThePixelEndBringsTheCacheCloserToExactRays) {
    // A VPL that none of its records sees takes each pixel's own record's answer
    // (InstantRadiositySettings::pixelEnd). A record that does not see its VPL answers from
    // the far side of whatever hides the VPL from it; on the Cornell box with a coarse cache
    // such answers darken the image (by 1-2.5% over eight cache seeds, where the pixel end
    // leaves 0.2-1%). Against exact rays with the same VPLs the pixel end's image is closer,
    // block by block and in the mean (4-25x lower relMSE in seven of those seeds, 1.3x in
    // the eighth).
    const int size = 32;
    test::CornellBoxCache c(size, 64, 64, 1);
    std::vector<Image> images;
    for (int mode = 0; mode < 3; ++mode) {
        InstantRadiositySettings s =
            settings(100, 2, mode == 0 ? VplVisibility::kExact : VplVisibility::kCache, 64);
        s.pixelEnd = mode == 2;
        InstantRadiosity ir(c.accel, c.camera, s, &c.cache, 6);
        images.push_back(render(ir, size, 4, 3));
    }
    const ImageErrors off = compareImages(blockMeans(images[1], 4), blockMeans(images[0], 4));
    const ImageErrors on = compareImages(blockMeans(images[2], 4), blockMeans(images[0], 4));
    EXPECT_LT(on.relMse, 0.5 * off.relMse);
    const float exact = off.meanReference.average();
    EXPECT_LT(std::abs(on.meanImage.average() - exact), std::abs(off.meanImage.average() - exact));
}

/// ir with exact visibility against `path`, both with direct light plus one bounce
/// (maxDepth 2). The only bias left in ir is the clamped geometry term, small on the Cornell
/// box (VPLs within 1% of the scene radius of a pixel: its corners).
void expectExactConvergesToOneBounce(const Scene& scene) {
    EmbreeScene accel(scene);
    const int size = 32;
    PerspectiveCamera camera(scene.camera, size, size);
    PathTracerSettings ps;
    ps.maxDepth = 2;
    PathTracer path(accel, camera, ps);
    Image reference = render(path, size, 1024, 11);

    InstantRadiositySettings s;
    s.vplPaths = 256;
    s.maxDepth = 2;
    InstantRadiosity ir(accel, camera, s, nullptr, 13);
    Image image = render(ir, size, 96, 17);

    ImageErrors e = compareImages(blockMeans(image, 4), blockMeans(reference, 4));
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(e.meanImage[k], e.meanReference[k], 0.02 * e.meanReference[k]) << k;
    // 8x8 blocks of 4x4 pixels: noise of both estimates is well below this.
    EXPECT_LT(e.relMse, 2e-3);

    // Without the indirect bounce both are direct light only, and agree as closely.
    s.maxDepth = 1;
    ps.maxDepth = 1;
    InstantRadiosity direct(accel, camera, s, nullptr, 13);
    PathTracer pathDirect(accel, camera, ps);
    ImageErrors d = compareImages(blockMeans(render(direct, size, 256, 17), 4),
                                  blockMeans(render(pathDirect, size, 256, 11), 4));
    EXPECT_LT(d.relMse, 2e-3);
    // The indirect bounce adds light: the comparison above is not direct light alone.
    EXPECT_GT(e.meanImage.average(), 1.05 * d.meanImage.average());
}

TEST(InstantRadiositySlow, ExactConvergesToOneBounceOfPathTracing) {
    expectExactConvergesToOneBounce(makeCornellBox());
}

// Glossy pixels and glossy VPLs go through their BSDFs in lanes (LobeMix::evalBatch), a
// batch of pairs at a time: the Cornell box's white walls as a substrate and its tall block
// as a rough metal must still converge to path tracing's one bounce.
TEST(InstantRadiositySlow, GlossySurfacesConvergeToOneBounceOfPathTracing) {
    Scene scene = makeCornellBox();
    ParamSet substrate;
    substrate.add(Param{"rgb", "Kd", {0.6f, 0.58f, 0.55f}, {}, {}, {}, false});
    substrate.add(Param{"rgb", "Ks", {0.3f, 0.3f, 0.3f}, {}, {}, {}, false});
    substrate.add(Param{"float", "uroughness", {0.25f}, {}, {}, {}, false});
    substrate.add(Param{"float", "vroughness", {0.25f}, {}, {}, {}, false});
    substrate.add(Param{"bool", "remaproughness", {}, {}, {false}, {}, false});
    ParamSet metal;
    metal.add(Param{"float", "roughness", {0.3f}, {}, {}, {}, false});
    metal.add(Param{"bool", "remaproughness", {}, {}, {false}, {}, false});
    const uint32_t glossy = uint32_t(scene.materials.size());
    scene.materials.push_back(makeMaterial("substrate", substrate, NamedTextures{}, LoadContext{}));
    scene.materials.push_back(makeMaterial("metal", metal, NamedTextures{}, LoadContext{}));
    scene.meshes[0].materialId = glossy;      // floor, ceiling, back wall
    scene.meshes[4].materialId = glossy + 1;  // the tall block
    scene.finalize();
    expectExactConvergesToOneBounce(scene);
}

// Point and spot lights deposit VPLs too: their indirect light must not go missing.
TEST(InstantRadiositySlow, PointAndSpotLightsLightThroughVpls) {
    Scene scene = makeCornellBox();
    for (TriangleMesh& m : scene.meshes)  // the area light's quad stays, dark
        if (m.lightId != kInvalidId) {
            m.lightId = kInvalidId;
            m.emission = Color();
        }
    scene.lights.clear();
    scene.lights.push_back(std::make_unique<PointLight>(Vec3(0.278f, 0.4f, 0.28f), Color(0.06f)));
    // Towards the floor's left half, so the red wall sees its light by VPLs only.
    const Transform spot =
        Transform::lookAt(Vec3(0.278f, 0.5f, 0.2f), Vec3(0.42f, 0.0f, 0.28f), Vec3(0, 0, 1))
            .inverse();
    scene.lights.push_back(std::make_unique<SpotLight>(spot, Color(0.2f), 35.0f, 10.0f));
    scene.finalize();
    expectExactConvergesToOneBounce(scene);
}

}  // namespace
}  // namespace viscache
