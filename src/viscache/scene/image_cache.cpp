#include "viscache/scene/image_cache.h"

#include <map>
#include <mutex>
#include <utility>

namespace viscache {

std::shared_ptr<const Image> loadImageShared(const std::string& path, bool srgbToLinear,
                                             const SourceLocation& where) {
    static std::mutex mutex;
    static std::map<std::pair<std::string, bool>, std::weak_ptr<const Image>> cache;
    auto key = std::make_pair(path, srgbToLinear);
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (auto it = cache.find(key); it != cache.end())
            if (auto image = it->second.lock()) return image;
    }
    // Decode outside the lock: a large texture must not stall other loader threads. Two
    // threads racing on one file both decode it; the first stored copy wins.
    auto image = std::make_shared<const Image>(loadImage(path, srgbToLinear, where));
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[key];
    if (auto existing = slot.lock()) return existing;
    slot = image;
    return image;
}

}  // namespace viscache
