// TEMPORARY STUB so the tree links while the appearance module is written; replaced by its owner.
#include "viscache/scene/image.h"
#include "viscache/util/error.h"

namespace viscache {
Image loadImage(const std::string& path, bool) { throw Error("loadImage not implemented: " + path); }
}  // namespace viscache
