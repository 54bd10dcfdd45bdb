#pragma once
// Orthonormal frame around a normal: local shading space has z along the normal.

#include "viscache/util/math.h"

namespace viscache {

/// Orthonormal basis (t, b, n); `toLocal` maps world directions to (x, y, z) = (t, b, n).
struct Frame {
    Vec3 t{1, 0, 0}, b{0, 1, 0}, n{0, 0, 1};

    Frame() = default;
    Frame(Vec3 t_, Vec3 b_, Vec3 n_) : t(t_), b(b_), n(n_) {}

    /// Builds a frame around unit normal `n` (Duff et al. 2017, branchless and continuous
    /// except at n.z = -0: stable for every unit vector).
    static Frame fromNormal(Vec3 n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        return Frame(Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x),
                     Vec3(b, sign + n.y * n.y * a, -n.y), n);
    }

    Vec3 toLocal(Vec3 v) const { return {dot(v, t), dot(v, b), dot(v, n)}; }
    Vec3 toWorld(Vec3 v) const { return t * v.x + b * v.y + n * v.z; }
};

}  // namespace viscache
