// Ray differentials at a hit, against the footprint that the geometry gives in closed form.
#include "viscache/render/uv_footprint.h"

#include <gtest/gtest.h>

namespace viscache {
namespace {

/// One triangle in the plane z = 0 with uv = (x, y) / 2, or pbrt's default uvs when `withUv`
/// is false.
Scene planeScene(bool withUv) {
    Scene scene;
    TriangleMesh mesh;
    mesh.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0)};
    mesh.indices = {0, 1, 2};
    if (withUv) mesh.uvs = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
    scene.meshes.push_back(mesh);
    return scene;
}

SurfaceHit hitAt(Vec3 p) {
    SurfaceHit hit;
    hit.p = p;
    hit.ng = Vec3(0, 0, 1);
    hit.ns = hit.ng;
    hit.uv = Vec2(p.x / 2, p.y / 2);
    hit.meshId = 0;
    hit.primId = 0;
    return hit;
}

TEST(UvFootprint, NeighbouringRaysGiveTheirUvOffsets) {
    // From 5 above the plane, a neighbour that meets it 0.1 further in x is 0.05 further in u.
    for (bool withUv : {true, false}) {
        const Scene scene = planeScene(withUv);
        const Vec3 origin(1.5f, 0.5f, 5.0f), p(1.5f, 0.5f, 0.0f);
        const TexCoord tc =
            uvFootprint(scene, hitAt(p), origin, normalize(p + Vec3(0.1f, 0, 0) - origin),
                        normalize(p + Vec3(0, 0.2f, 0) - origin));
        EXPECT_NEAR(tc.dx.x, 0.05f, 1e-5f) << withUv;
        EXPECT_NEAR(tc.dx.y, 0.0f, 1e-5f) << withUv;
        EXPECT_NEAR(tc.dy.x, 0.0f, 1e-5f) << withUv;
        EXPECT_NEAR(tc.dy.y, 0.1f, 1e-5f) << withUv;
    }
}

TEST(UvFootprint, GrazingNeighboursLeaveNoFootprint) {
    // A neighbour parallel to the plane never meets it: no footprint rather than an infinite one.
    const Scene scene = planeScene(true);
    const Vec3 origin(1.5f, 0.5f, 5.0f), p(1.5f, 0.5f, 0.0f);
    const TexCoord tc = uvFootprint(scene, hitAt(p), origin, Vec3(1, 0, 0), Vec3(0, 1, 0));
    EXPECT_EQ(tc.dx.x, 0.0f);
    EXPECT_EQ(tc.dy.y, 0.0f);
    EXPECT_EQ(tc.uv.x, 0.75f);
}

}  // namespace
}  // namespace viscache
