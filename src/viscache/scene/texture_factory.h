#pragma once
// Builds textures from pbrt "Texture" directives and from material parameters.

#include <map>
#include <string>

#include "viscache/scene/load_context.h"
#include "viscache/scene/params.h"
#include "viscache/scene/texture.h"

namespace viscache {

/// Textures declared so far with the Texture directive, by name.
struct NamedTextures {
    std::map<std::string, ColorTexturePtr> colors;  ///< "spectrum"/"color"/"rgb" textures
    std::map<std::string, FloatTexturePtr> floats;  ///< "float" textures
};

/// Texture "name" "spectrum" "CLASS" ...: CLASS is imagemap, checkerboard, constant or scale.
/// A missing image file throws MissingFileError unless ctx.ignoreMissing (then a warning
/// naming the file and a constant fallback of 0.5 grey). Unknown classes: warning, constant.
ColorTexturePtr makeColorTexture(const std::string& className, const ParamSet& params,
                                 const NamedTextures& named, const LoadContext& ctx);
/// Texture "name" "float" "CLASS" ... (same classes; images are converted to their average).
FloatTexturePtr makeFloatTexture(const std::string& className, const ParamSet& params,
                                 const NamedTextures& named, const LoadContext& ctx);

/// A colour-valued material parameter: "texture NAME", "rgb"/"spectrum" constant, or `def`.
/// An unknown texture name is an Error at the parameter's location.
ColorTexturePtr getColorParam(const ParamSet& params, const std::string& name, Color def,
                              const NamedTextures& named);
/// A float-valued material parameter: "texture NAME", "float" constant, or `def`.
FloatTexturePtr getFloatParam(const ParamSet& params, const std::string& name, float def,
                              const NamedTextures& named);

}  // namespace viscache
