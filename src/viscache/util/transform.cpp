#include "viscache/util/transform.h"

#include <cmath>
#include <utility>

namespace viscache {

Matrix4 Matrix4::identity() {
    Matrix4 r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = 1.0;
    return r;
}

Matrix4 Matrix4::fromColumnMajor(const double v[16]) {
    Matrix4 r;
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) r.m[row][col] = v[col * 4 + row];
    return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += m[i][k] * o.m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

Matrix4 Matrix4::transposed() const {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
    return r;
}

Matrix4 Matrix4::inverted(bool* ok) const {
    Matrix4 a = *this, inv = identity();
    for (int col = 0; col < 4; ++col) {
        int pivot = col;
        for (int row = col + 1; row < 4; ++row)
            if (std::abs(a.m[row][col]) > std::abs(a.m[pivot][col])) pivot = row;
        if (std::abs(a.m[pivot][col]) < 1e-300 || !std::isfinite(a.m[pivot][col])) {
            if (ok) *ok = false;
            return Matrix4{};
        }
        std::swap(a.m[col], a.m[pivot]);
        std::swap(inv.m[col], inv.m[pivot]);
        double d = 1.0 / a.m[col][col];
        for (int j = 0; j < 4; ++j) {
            a.m[col][j] *= d;
            inv.m[col][j] *= d;
        }
        for (int row = 0; row < 4; ++row) {
            if (row == col) continue;
            double f = a.m[row][col];
            if (f == 0) continue;
            for (int j = 0; j < 4; ++j) {
                a.m[row][j] -= f * a.m[col][j];
                inv.m[row][j] -= f * inv.m[col][j];
            }
        }
    }
    if (ok) *ok = true;
    return inv;
}

Transform::Transform(const Matrix4& m) : m_m(m), m_inv(m.inverted()) {}

Transform Transform::translate(Vec3 d) {
    Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][3] = d[i];
        inv.m[i][3] = -d[i];
    }
    return {m, inv};
}

Transform Transform::scale(Vec3 s) {
    Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
    for (int i = 0; i < 3; ++i) {
        m.m[i][i] = s[i];
        inv.m[i][i] = s[i] != 0 ? 1.0 / s[i] : 0.0;
    }
    return {m, inv};
}

Transform Transform::rotate(double degrees, Vec3 axisIn) {
    double len = std::sqrt(double(axisIn.x) * axisIn.x + double(axisIn.y) * axisIn.y +
                           double(axisIn.z) * axisIn.z);
    if (len == 0) return Transform();
    double a[3] = {axisIn.x / len, axisIn.y / len, axisIn.z / len};
    double theta = degrees * 3.14159265358979323846 / 180.0;
    double s = std::sin(theta), c = std::cos(theta);
    Matrix4 m = Matrix4::identity();
    m.m[0][0] = a[0] * a[0] + (1 - a[0] * a[0]) * c;
    m.m[0][1] = a[0] * a[1] * (1 - c) - a[2] * s;
    m.m[0][2] = a[0] * a[2] * (1 - c) + a[1] * s;
    m.m[1][0] = a[0] * a[1] * (1 - c) + a[2] * s;
    m.m[1][1] = a[1] * a[1] + (1 - a[1] * a[1]) * c;
    m.m[1][2] = a[1] * a[2] * (1 - c) - a[0] * s;
    m.m[2][0] = a[0] * a[2] * (1 - c) - a[1] * s;
    m.m[2][1] = a[1] * a[2] * (1 - c) + a[0] * s;
    m.m[2][2] = a[2] * a[2] + (1 - a[2] * a[2]) * c;
    return {m, m.transposed()};
}

Transform Transform::lookAt(Vec3 eye, Vec3 target, Vec3 up) {
    // pbrt-v3: camera space is left-handed, +z towards the target, +y up, +x to the right.
    auto norm = [](const double v[3], double out[3]) {
        double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (int i = 0; i < 3; ++i) out[i] = l > 0 ? v[i] / l : 0;
    };
    auto crossd = [](const double a[3], const double b[3], double out[3]) {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    };
    double dirRaw[3] = {double(target.x) - eye.x, double(target.y) - eye.y, double(target.z) - eye.z};
    double dir[3], upn[3], upRaw[3] = {up.x, up.y, up.z}, right[3], rightRaw[3], newUp[3];
    norm(dirRaw, dir);
    norm(upRaw, upn);
    crossd(upn, dir, rightRaw);
    norm(rightRaw, right);
    crossd(dir, right, newUp);
    Matrix4 camToWorld = Matrix4::identity();
    for (int i = 0; i < 3; ++i) {
        camToWorld.m[i][0] = right[i];
        camToWorld.m[i][1] = newUp[i];
        camToWorld.m[i][2] = dir[i];
        camToWorld.m[i][3] = eye[i];
    }
    return Transform(camToWorld.inverted(), camToWorld);
}

bool Transform::swapsHandedness() const {
    const auto& a = m_m.m;
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                 a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    return det < 0;
}

Vec3 Transform::applyPoint(Vec3 p) const {
    const auto& a = m_m.m;
    double r[4];
    for (int i = 0; i < 4; ++i) r[i] = a[i][0] * p.x + a[i][1] * p.y + a[i][2] * p.z + a[i][3];
    if (r[3] != 1.0 && r[3] != 0.0) {
        for (int i = 0; i < 3; ++i) r[i] /= r[3];
    }
    return {float(r[0]), float(r[1]), float(r[2])};
}

Vec3 Transform::applyVector(Vec3 v) const {
    const auto& a = m_m.m;
    return {float(a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z),
            float(a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z),
            float(a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z)};
}

Vec3 Transform::applyNormal(Vec3 n) const {
    const auto& a = m_inv.m;  // transpose of the inverse
    return {float(a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z),
            float(a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z),
            float(a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z)};
}

}  // namespace viscache
