#pragma once
// Where a surface's textures are looked up: its uv and the uv footprint of the pixel that sees
// it (pbrt's dudx, dvdx, dudy, dvdy from ray differentials), which selects how much of an
// image map is averaged (scene/mip_map.h).

#include "viscache/util/math.h"

namespace viscache {

/// A texture lookup point. `dx` and `dy` are how uv changes from one camera sample to the
/// next in x and in y (at later bounces pbrt-v4's approximation from the camera); they are
/// zero where nothing is known (the cache's vertices, which store uv only, and VPLs): image
/// maps are then looked up at their finest level.
struct TexCoord {
    Vec2 uv;
    Vec2 dx{0.0f, 0.0f};
    Vec2 dy{0.0f, 0.0f};

    TexCoord() = default;
    // Implicit: a bare uv is a lookup without a footprint.
    TexCoord(Vec2 uv_) : uv(uv_) {}  // NOLINT(google-explicit-constructor)
    TexCoord(Vec2 uv_, Vec2 dx_, Vec2 dy_) : uv(uv_), dx(dx_), dy(dy_) {}
};

}  // namespace viscache
