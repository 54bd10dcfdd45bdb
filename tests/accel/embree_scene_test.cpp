#include "viscache/accel/embree_scene.h"

#include <gtest/gtest.h>

#include <cmath>

#include "viscache/scene/default_scenes.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {
namespace {

Scene unitQuadScene() {
    Scene scene;
    TriangleMesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    quad.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.indices = {0, 1, 2, 0, 2, 3};
    quad.materialId = 3;
    scene.meshes.push_back(quad);
    return scene;
}

TEST(EmbreeScene, ClosestHitReportsPositionNormalsAndUv) {
    Scene scene = unitQuadScene();
    EmbreeScene accel(scene);
    SurfaceHit hit;
    ASSERT_TRUE(accel.intersect(Ray{{0.25f, 0.75f, 2.0f}, {0, 0, -1}}, &hit));
    EXPECT_NEAR(hit.t, 2.0f, 1e-6f);
    EXPECT_NEAR(hit.p.x, 0.25f, 1e-6f);
    EXPECT_NEAR(hit.p.y, 0.75f, 1e-6f);
    EXPECT_NEAR(hit.uv.x, 0.25f, 1e-6f);  // uv equals xy on this quad
    EXPECT_NEAR(hit.uv.y, 0.75f, 1e-6f);
    EXPECT_NEAR(hit.ng.z, 1.0f, 1e-6f);
    EXPECT_NEAR(hit.ns.z, 1.0f, 1e-6f);
    EXPECT_EQ(hit.materialId, 3u);
    EXPECT_EQ(hit.primId, 1u);  // the (0,2,3) triangle holds the upper-left half
}

TEST(EmbreeScene, ShadowRaysReachGrazingTargetsUnblockedAndStopAtBlockers) {
    // A large quad, scaled up from the unit one, seen from a point 0.05 above it whose
    // surface faces it (the outside of a window wall facing a light quad behind it):
    // targets on the quad at grazing angles are visible, whatever the origin's offset.
    Scene scene = unitQuadScene();
    for (Vec3& p : scene.meshes[0].positions) p = p * 20.0f - Vec3(10, 10, 0);
    EmbreeScene accel(scene);
    const Vec3 p(0, 0, 0.05f), ng(0, 0, -1);
    Rng rng(5);
    int blockedAlongDir = 0;
    for (int i = 0; i < 200; ++i) {
        const float angle = 6.2831853f * rng.nextFloat(), reach = 1.0f + 8.0f * rng.nextFloat();
        const Vec3 target(reach * std::cos(angle), reach * std::sin(angle), 0.0f);
        const float dist = length(target - p);
        const Ray shadow = accel.shadowRay(p, ng, (target - p) / dist, dist);
        ASSERT_FALSE(accel.occluded(shadow)) << "target " << target.x << " " << target.y;
        // The naive ray, along dir from the offset origin, meets the quad inside the margin.
        const Vec3 dir = (target - p) / dist;
        blockedAlongDir += accel.occluded(
            Ray{accel.offsetOrigin(p, ng, dir), dir, 0.0f, dist * (1 - 1e-4f) - accel.epsilon()});
    }
    EXPECT_GT(blockedAlongDir, 100);  // the scene tells the two apart
    // A target beyond the quad (below it) is blocked by it; one beside p is not.
    const Vec3 below(1, 1, -1);
    EXPECT_TRUE(accel.occluded(accel.shadowRay(p, ng, normalize(below - p), length(below - p))));
    const Vec3 beside(1, 1, 0.05f);
    EXPECT_FALSE(accel.occluded(accel.shadowRay(p, ng, normalize(beside - p), length(beside - p))));
}

TEST(EmbreeScene, MissAndOcclusionRespectTheInterval) {
    Scene scene = unitQuadScene();
    EmbreeScene accel(scene);
    SurfaceHit hit;
    EXPECT_FALSE(accel.intersect(Ray{{2, 2, 1}, {0, 0, -1}}, &hit));
    EXPECT_TRUE(accel.occluded(Ray{{0.5f, 0.5f, 1}, {0, 0, -1}, 0.0f, 1.5f}));
    EXPECT_FALSE(accel.occluded(Ray{{0.5f, 0.5f, 1}, {0, 0, -1}, 0.0f, 0.5f}));
}

// The stream entry point must answer exactly like single rays (Embree's exact reference).
TEST(EmbreeScene, StreamAgreesWithSingleRays) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    Rng rng(3);
    std::vector<Ray> rays;
    Vec3 origin(0.278f, 0.27f, 0.28f);  // inside the box
    for (int i = 0; i < 1000; ++i) rays.push_back(Ray{origin, sampleUniformSphere(rng.next2D())});
    for (bool coherent : {false, true}) {
        std::vector<SurfaceHit> hits(rays.size());
        std::unique_ptr<bool[]> found(new bool[rays.size()]);
        accel.intersectStream(rays.data(), rays.size(), hits.data(), found.get(), coherent);
        for (size_t i = 0; i < rays.size(); ++i) {
            SurfaceHit single;
            bool f = accel.intersect(rays[i], &single);
            ASSERT_EQ(found[i], f);
            if (!f) continue;
            EXPECT_FLOAT_EQ(hits[i].t, single.t);
            EXPECT_EQ(hits[i].meshId, single.meshId);
            EXPECT_EQ(hits[i].primId, single.primId);
        }
    }
}

// Shadow rays from many points towards one (instant radiosity's per-VPL batches), some
// of them ending before the wall they point at, answered as single occlusion rays do.
TEST(EmbreeScene, OcclusionStreamAgreesWithSingleRays) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    Rng rng(5);
    const Vec3 target(0.278f, 0.5f, 0.28f);
    std::vector<Ray> rays;
    for (int i = 0; i < 700; ++i) {
        Vec3 d = sampleUniformSphere(rng.next2D());
        rays.push_back(Ray{target + d * 0.3f, -d, 0.0f, 0.6f * rng.nextFloat()});
    }
    int blockedCount = 0;
    for (bool coherent : {false, true}) {
        std::unique_ptr<bool[]> blocked(new bool[rays.size()]);
        accel.occludedStream(rays.data(), rays.size(), blocked.get(), coherent);
        for (size_t i = 0; i < rays.size(); ++i) {
            ASSERT_EQ(blocked[i], accel.occluded(rays[i])) << i;
            blockedCount += blocked[i];
        }
    }
    // Both answers occur, or agreeing would prove little.
    EXPECT_GT(blockedCount, 50);
    EXPECT_LT(blockedCount, 2 * int(rays.size()) - 50);
}

TEST(EmbreeScene, EveryRayFromInsideTheClosedBoxHits) {
    Scene scene = makeCornellBox();
    EmbreeScene accel(scene);
    Rng rng(9);
    // The published box has no front wall: rays towards -z (the camera) escape.
    int hits = 0, towardsBack = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 d = sampleUniformSphere(rng.next2D());
        if (d.z < 0.2f) continue;
        ++towardsBack;
        SurfaceHit h;
        hits += accel.intersect(Ray{{0.278f, 0.27f, 0.1f}, d}, &h);
    }
    EXPECT_EQ(hits, towardsBack);
}

}  // namespace
}  // namespace viscache
