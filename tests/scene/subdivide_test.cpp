#include "viscache/scene/subdivide.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "support/scene_factories.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/scene/camera.h"
#include "viscache/scene/default_scenes.h"
#include "viscache/util/rng.h"

namespace viscache {
namespace {

TEST(Subdivide, EachTriangleBecomesFourPerLevelAndEdgesStayShared) {
    // A closed box with uvs (welded: its vertices shared): every edge is used by exactly two
    // triangles, before and after, when midpoints are shared along edges.
    Scene scene;
    TriangleMesh box = test::makeBoxMesh(Vec3(0, 0, 0), Vec3(1, 2, 3));
    for (const Vec3& p : box.positions) box.uvs.push_back(Vec2(p.x, p.y + p.z));
    scene.meshes.push_back(box);
    auto edgeUses = [](const TriangleMesh& m) {
        std::map<std::pair<uint32_t, uint32_t>, int> uses;
        for (size_t t = 0; t < m.triangleCount(); ++t)
            for (size_t k = 0; k < 3; ++k) {
                const uint32_t a = m.indices[3 * t + k], b = m.indices[3 * t + (k + 1) % 3];
                ++uses[{std::min(a, b), std::max(a, b)}];
            }
        return uses;
    };
    for (const auto& [edge, n] : edgeUses(scene.meshes[0])) ASSERT_EQ(n, 2);
    const uint64_t before = uint64_t(scene.triangleCount());
    EXPECT_EQ(subdividedTriangles(scene, 2), 16 * before);
    subdivideScene(scene, 2);
    EXPECT_EQ(uint64_t(scene.triangleCount()), 16 * before);
    for (const auto& [edge, n] : edgeUses(scene.meshes[0])) EXPECT_EQ(n, 2);
}

TEST(Subdivide, SurfacesNormalsAndUvsDoNotChange) {
    // The same camera rays against the scene and its subdivision (Embree's exact hits): the
    // same distances, shading normals, uvs and materials, up to rounding.
    Scene original = makeCornellBox();
    Scene fine = makeCornellBox();
    subdivideScene(fine, 3);
    EmbreeScene a(original), b(fine);
    PerspectiveCamera camera(original.camera, 64, 64);
    Rng rng(9);
    int hits = 0;
    for (int k = 0; k < 4000; ++k) {
        const Vec2 u = rng.next2D();
        const Ray ray = camera.generateRay(64.0f * u.x, 64.0f * u.y);
        SurfaceHit ha, hb;
        const bool fa = a.intersect(ray, &ha), fb = b.intersect(ray, &hb);
        ASSERT_EQ(fa, fb) << k;
        if (!fa) continue;
        ++hits;
        EXPECT_NEAR(ha.t, hb.t, 1e-4f * ha.t) << k;
        EXPECT_EQ(ha.materialId, hb.materialId) << k;
        EXPECT_EQ(ha.meshId, hb.meshId) << k;
        EXPECT_GT(dot(ha.ns, hb.ns), 1.0f - 1e-5f) << k;
        EXPECT_GT(dot(ha.ng, hb.ng), 1.0f - 1e-5f) << k;
        EXPECT_NEAR(ha.uv.x, hb.uv.x, 1e-4f) << k;
        EXPECT_NEAR(ha.uv.y, hb.uv.y, 1e-4f) << k;
    }
    EXPECT_GT(hits, 3000);
}

TEST(Subdivide, AreaLightsKeepTheirPower) {
    Scene original = makeCornellBox();
    Scene fine = makeCornellBox();
    subdivideScene(fine, 2);
    ASSERT_EQ(original.lights.size(), fine.lights.size());
    for (size_t i = 0; i < original.lights.size(); ++i)
        EXPECT_NEAR(fine.lights[i]->power(), original.lights[i]->power(),
                    1e-4f * original.lights[i]->power());
}

TEST(Subdivide, ALevelThatCannotFitIsRefusedBeforeAllocating) {
    Scene scene = makeCornellBox();
    const uint64_t before = uint64_t(scene.triangleCount());
    try {
        subdivideScene(scene, 15);  // 4^15 times the box: far past any machine's memory
        FAIL() << "15 levels were accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--subdivide 15"), std::string::npos) << e.what();
    }
    EXPECT_EQ(uint64_t(scene.triangleCount()), before);
}

}  // namespace
}  // namespace viscache
