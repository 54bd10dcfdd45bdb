#pragma once
// Builds materials from pbrt "Material" / "MakeNamedMaterial" parameters.

#include <map>
#include <memory>
#include <string>

#include "viscache/scene/load_context.h"
#include "viscache/scene/material.h"
#include "viscache/scene/params.h"
#include "viscache/scene/texture_factory.h"

namespace viscache {

/// Materials declared so far with MakeNamedMaterial, by name (for "mix").
using NamedMaterials = std::map<std::string, std::shared_ptr<const Material>>;

/// Material of pbrt type `type` ("matte", "substrate", "plastic", "metal", "mirror", "glass",
/// "uber", "mix"; "" or "none" gives nullptr, an interface with no surface). Unknown types give
/// a warning at ctx.location and a grey matte. `materials` (default none) resolves "mix"'s
/// namedmaterial1/2; without it, or with a name it lacks, "mix" warns and uses what it finds.
std::shared_ptr<const Material> makeMaterial(const std::string& type, const ParamSet& params,
                                             const NamedTextures& named, const LoadContext& ctx,
                                             const NamedMaterials* materials = nullptr);

/// The default material of pbrt-v3 (matte, Kd 0.5) used before any Material directive.
std::shared_ptr<const Material> makeDefaultMaterial();

}  // namespace viscache
