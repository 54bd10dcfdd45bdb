#pragma once
// Saving and loading the visibility cache (SPEC 6 "save and load"): a versioned,
// little-endian binary file with the scene's fingerprint and checksums, so a cache built once
// is reused for its scene and refused, with a clear message, for any other or when damaged.
// The layout is documented in docs/cache_file_format.md.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "viscache/cache/visibility_cache.h"
#include "viscache/scene/scene.h"
#include "viscache/util/large_array.h"

namespace viscache {

/// Version of the cache file format this build writes and reads.
inline constexpr uint32_t kCacheFileVersion = 2;

/// Writes every live record of `cache` (position, normal, links, rho, gamma, utility,
/// serial, distance map and payload), its configuration and scale to `path`, with the
/// fingerprint of `scene` (the scene its maps were rendered from). The file is written
/// beside `path` and renamed over it at the end, so a failed save never leaves a partial
/// cache under that name. Throws Error naming the file when it cannot be written.
void saveCache(const VisibilityCache& cache, const Scene& scene, const std::string& path);

/// Reads a cache saved by saveCache for `scene`. Records keep their slots (so links and any
/// slot-keyed answer are those of the saved cache) and every field saveCache wrote; the
/// spatial index is rebuilt from the positions. Throws Error naming the file when it is
/// absent, not a cache file, of another format version, truncated, corrupt (a checksum or a
/// field does not match) or built for another scene.
std::unique_ptr<VisibilityCache> loadCache(const std::string& path, const Scene& scene);

/// The bytes saveCache would write, in memory (huge pages: hundreds of megabytes are
/// written once): for sending a cache to other processes (the ranks of an MPI job) without a
/// file.
LargeArray<char> cacheToBytes(const VisibilityCache& cache, const Scene& scene);

/// loadCache from the `size` bytes at `data` (as cacheToBytes makes them), with all of its
/// checks; `name` names them in errors.
std::unique_ptr<VisibilityCache> cacheFromBytes(const char* data, size_t size,
                                                const std::string& name, const Scene& scene);

/// What a cache file holds, read without its scene (`viscache cache inspect`).
struct CacheFileSummary {
    uint32_t version = 0;
    uint64_t sceneFingerprint = 0;  ///< sceneFingerprint() of the scene it was built for
    CacheConfig config;
    float scale = 0.0f;             ///< the scene scale s when it was saved
    uint64_t fileBytes = 0;
    size_t memoryBytes = 0;         ///< what the loaded cache allocates (VisibilityCache::bytes)
    /// Per live record, in slot order.
    std::vector<float> rho, gamma, utility;
    uint32_t records() const { return uint32_t(rho.size()); }
};

/// Reads and verifies a whole cache file (every checksum, as loadCache does) but keeps only
/// its header and the records' statistics; needs no scene. Throws Error like loadCache.
CacheFileSummary readCacheSummary(const std::string& path);

}  // namespace viscache
