#pragma once
// Affine/projective 4x4 transforms in double precision (scene files chain many of them; the
// result is applied to float geometry once, at load time).

#include <array>

#include "viscache/util/math.h"

namespace viscache {

/// Row-major 4x4 matrix: m[row][col]; points are column vectors (p' = M p).
struct Matrix4 {
    std::array<std::array<double, 4>, 4> m{};

    static Matrix4 identity();
    /// From 16 values in pbrt file order (column-major: the last four hold the translation).
    static Matrix4 fromColumnMajor(const double v[16]);
    Matrix4 operator*(const Matrix4& o) const;
    Matrix4 transposed() const;
    /// Inverse by Gauss-Jordan with partial pivoting; `ok` is false for singular matrices.
    Matrix4 inverted(bool* ok = nullptr) const;
    bool operator==(const Matrix4& o) const = default;
};

/// A transform with its inverse kept alongside (normals need the inverse transpose).
class Transform {
public:
    Transform() : m_m(Matrix4::identity()), m_inv(Matrix4::identity()) {}
    /// Computes the inverse; a singular matrix gets a zero inverse (callers validate).
    explicit Transform(const Matrix4& m);
    Transform(const Matrix4& m, const Matrix4& inv) : m_m(m), m_inv(inv) {}

    static Transform translate(Vec3 d);
    static Transform scale(Vec3 s);
    /// Rotation by `degrees` about `axis` (pbrt's Rotate directive).
    static Transform rotate(double degrees, Vec3 axis);
    /// pbrt's LookAt: the world-to-camera transform of a camera at `eye` looking at `target`.
    static Transform lookAt(Vec3 eye, Vec3 target, Vec3 up);

    Transform operator*(const Transform& o) const { return {m_m * o.m_m, o.m_inv * m_inv}; }
    Transform inverse() const { return {m_inv, m_m}; }
    const Matrix4& matrix() const { return m_m; }
    const Matrix4& inverseMatrix() const { return m_inv; }
    bool isIdentity() const { return m_m == Matrix4::identity(); }
    /// True when the transform flips handedness (negative determinant of the 3x3 part).
    bool swapsHandedness() const;

    Vec3 applyPoint(Vec3 p) const;
    Vec3 applyVector(Vec3 v) const;
    /// Normals transform with the inverse transpose; the result is not normalised.
    Vec3 applyNormal(Vec3 n) const;

private:
    Matrix4 m_m, m_inv;
};

}  // namespace viscache
