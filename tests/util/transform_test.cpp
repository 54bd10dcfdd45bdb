#include "viscache/util/transform.h"

#include <gtest/gtest.h>

namespace viscache {
namespace {

void expectNear(Vec3 a, Vec3 b, float tol = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Transform, InverseUndoesAGeneralMatrix) {
    const double v[16] = {2, 0.5, 0, 0, -1, 3, 0.25, 0, 0.5, 0, 1.5, 0, 4, -2, 7, 1};
    Transform t(Matrix4::fromColumnMajor(v));
    Vec3 p(0.3f, -1.2f, 2.5f);
    expectNear(t.inverse().applyPoint(t.applyPoint(p)), p);
    Matrix4 id = t.matrix() * t.inverseMatrix();
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) EXPECT_NEAR(id.m[i][j], i == j ? 1.0 : 0.0, 1e-12);
}

TEST(Transform, ColumnMajorPutsTranslationInTheLastFourValues) {
    const double v[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
    Transform t(Matrix4::fromColumnMajor(v));
    expectNear(t.applyPoint(Vec3(0, 0, 0)), Vec3(1, 2, 3));
    expectNear(t.applyVector(Vec3(1, 0, 0)), Vec3(1, 0, 0));  // vectors ignore translation
}

TEST(Transform, RotateNinetyDegreesAboutZMapsXToY) {
    expectNear(Transform::rotate(90, Vec3(0, 0, 1)).applyVector(Vec3(1, 0, 0)), Vec3(0, 1, 0));
    expectNear(Transform::rotate(90, Vec3(1, 0, 0)).applyVector(Vec3(0, 1, 0)), Vec3(0, 0, 1));
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
    Transform s = Transform::scale(Vec3(1, 4, 0.5f)) * Transform::rotate(30, Vec3(1, 1, 0));
    Vec3 tangent = normalize(Vec3(1, -1, 0.2f));
    Vec3 normal = normalize(cross(tangent, Vec3(0, 0, 1)));
    EXPECT_NEAR(dot(s.applyVector(tangent), s.applyNormal(normal)), 0.0f, 1e-5f);
}

TEST(Transform, LookAtPutsTheEyeAtTheOriginAndTheTargetOnPlusZ) {
    Vec3 eye(1, 2, 3), target(4, 2, -1);
    Transform worldToCamera = Transform::lookAt(eye, target, Vec3(0, 1, 0));
    expectNear(worldToCamera.applyPoint(eye), Vec3(0, 0, 0));
    Vec3 t = worldToCamera.applyPoint(target);
    expectNear(t, Vec3(0, 0, distance(eye, target)), 1e-4f);
    // Up stays up (+y) in camera space.
    EXPECT_GT(worldToCamera.applyVector(Vec3(0, 1, 0)).y, 0.99f);
}

TEST(Transform, SwapsHandednessOnlyForMirrors) {
    EXPECT_TRUE(Transform::scale(Vec3(-1, 1, 1)).swapsHandedness());
    EXPECT_FALSE(Transform::rotate(45, Vec3(0, 1, 0)).swapsHandedness());
}

TEST(Transform, SingularMatrixReportsFailure) {
    Matrix4 m = Matrix4::identity();
    m.m[2][2] = 0;
    bool ok = true;
    m.inverted(&ok);
    EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace viscache
