// TEMPORARY STUB so the tree links while the appearance module is written; replaced by its owner.
#include "viscache/scene/texture_factory.h"

namespace viscache {
ColorTexturePtr makeColorTexture(const std::string&, const ParamSet&, const NamedTextures&,
                                 const LoadContext&) { return nullptr; }
FloatTexturePtr makeFloatTexture(const std::string&, const ParamSet&, const NamedTextures&,
                                 const LoadContext&) { return nullptr; }
ColorTexturePtr getColorParam(const ParamSet&, const std::string&, Color, const NamedTextures&) {
    return nullptr;
}
FloatTexturePtr getFloatParam(const ParamSet&, const std::string&, float, const NamedTextures&) {
    return nullptr;
}
}  // namespace viscache
