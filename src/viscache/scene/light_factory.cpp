// TEMPORARY STUB so the tree links while the lights module is written; replaced by its owner.
#include "viscache/scene/light_factory.h"

namespace viscache {
std::unique_ptr<Light> makeLight(const std::string&, const ParamSet&, const Transform&,
                                 const LoadContext&) { return nullptr; }
std::unique_ptr<Light> makeAreaLight(const TriangleMesh&) { return nullptr; }
}  // namespace viscache
