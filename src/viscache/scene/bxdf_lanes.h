#pragma once
// Lobes evaluated for many incident directions at once, in Highway vectors as wide as the CPU
// has (dynamic dispatch, util/simd.h): instant radiosity evaluates a glossy pixel's BSDF for
// the VPLs that light it, and a glossy VPL's for the pixels it lights (Bxdf::evalBatch).
// Each kernel computes what the lobe's eval computes, in the same order of operations.

#include "viscache/scene/fresnel.h"
#include "viscache/util/math.h"

namespace viscache {

/// Directions in a batch: a multiple of this many (padding is evaluated and ignored).
inline constexpr int kBsdfLanes = 16;

/// Unit directions in the local shading frame, as structure of arrays.
struct DirectionBatch {
    const float *x, *y, *z;
    int count;  ///< a multiple of kBsdfLanes
};

/// Colours of a batch, as structure of arrays; kernels add to them.
struct ColorBatch {
    float *r, *g, *b;
};

namespace lanes {

/// LambertBxdf::eval(wo, wi[k]) added to out[k].
void lambert(Color r, Vec3 wo, const DirectionBatch& wi, ColorBatch out);
/// FresnelBlendBxdf::eval (diffuse rd, specular rs, GGX alphas) added to out.
void fresnelBlend(Color rd, Color rs, float alphaX, float alphaY, Vec3 wo,
                  const DirectionBatch& wi, ColorBatch out);
/// MicrofacetReflectionBxdf::eval (reflectance r, GGX alphas, Fresnel term) added to out.
void microfacetReflection(Color r, float alphaX, float alphaY, const Fresnel& fresnel, Vec3 wo,
                          const DirectionBatch& wi, ColorBatch out);

}  // namespace lanes
}  // namespace viscache
