#pragma once
// Builds materials from pbrt "Material" / "MakeNamedMaterial" parameters.

#include <memory>
#include <string>

#include "viscache/scene/load_context.h"
#include "viscache/scene/material.h"
#include "viscache/scene/params.h"
#include "viscache/scene/texture_factory.h"

namespace viscache {

/// Material of pbrt type `type` ("matte", "substrate", "plastic", "metal", "mirror", "glass",
/// "uber"; "" or "none" gives nullptr, an interface with no surface). Unknown types give a
/// warning at ctx.location and a grey matte.
std::shared_ptr<const Material> makeMaterial(const std::string& type, const ParamSet& params,
                                             const NamedTextures& named, const LoadContext& ctx);

/// The default material of pbrt-v3 (matte, Kd 0.5) used before any Material directive.
std::shared_ptr<const Material> makeDefaultMaterial();

}  // namespace viscache
