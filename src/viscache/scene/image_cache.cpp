#include "viscache/scene/image_cache.h"

#include <utility>

#include "viscache/util/weak_cache.h"

namespace viscache {

std::shared_ptr<const Image> loadImageShared(const std::string& path, bool srgbToLinear,
                                             const SourceLocation& where) {
    static WeakCache<std::pair<std::string, bool>, Image> cache;
    return cache.get({path, srgbToLinear}, [&] {
        return std::make_shared<const Image>(loadImage(path, srgbToLinear, where));
    });
}

}  // namespace viscache
