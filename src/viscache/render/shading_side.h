#pragma once
// Which side of a surface a path vertex shades: shared by the path tracer and the VPL tracer.

#include "viscache/scene/material.h"
#include "viscache/util/frame.h"

namespace viscache {

/// The normals and shading frame of a hit as seen along `wo` (pointing away from it).
struct ShadingSide {
    Vec3 ng, ns;
    Frame frame;
};

/// Opaque surfaces are two-sided: the side `wo` is on is shaded. Transmissive ones keep the
/// mesh orientation so that entering and leaving are told apart. A shading normal on the
/// other side of the geometric one than it should be (interpolation) is replaced by it.
inline ShadingSide shadingSide(const Material& material, Vec3 ng, Vec3 ns, Vec3 wo) {
    if (!material.isTransmissive() && dot(wo, ng) < 0) {
        ng = -ng;
        ns = -ns;
    }
    if (dot(ns, ng) < 0 && !material.isTransmissive()) ns = ng;
    return {ng, ns, Frame::fromNormal(ns)};
}

}  // namespace viscache
