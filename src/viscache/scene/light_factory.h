#pragma once
// Builds lights from pbrt "LightSource" directives and from emissive meshes.

#include <memory>
#include <string>

#include "viscache/scene/light.h"
#include "viscache/scene/load_context.h"
#include "viscache/scene/mesh.h"
#include "viscache/scene/params.h"
#include "viscache/util/transform.h"

namespace viscache {

/// LightSource "TYPE" ...: "point", "spot", "distant", "infinite" (constant "L", or "mapname"
/// with an equirectangular PFM/EXR map, importance-sampled). `lightToWorld` is the CTM at the
/// directive. A missing map throws MissingFileError unless ctx.ignoreMissing (then a warning
/// and a constant map). Unknown types: warning, nullptr.
std::unique_ptr<Light> makeLight(const std::string& type, const ParamSet& params,
                                 const Transform& lightToWorld, const LoadContext& ctx);

/// Diffuse area light over all triangles of `mesh` (uses mesh.emission, twoSidedEmission,
/// flipNormals; copies the geometry it needs, so the mesh may move afterwards).
std::unique_ptr<Light> makeAreaLight(const TriangleMesh& mesh);

}  // namespace viscache
