// TEMPORARY STUB so the tree links while the appearance module is written; replaced by its owner.
#include "viscache/scene/material_factory.h"

namespace viscache {
std::shared_ptr<const Material> makeMaterial(const std::string&, const ParamSet&,
                                             const NamedTextures&, const LoadContext&) {
    return nullptr;
}
std::shared_ptr<const Material> makeDefaultMaterial() { return nullptr; }
}  // namespace viscache
