#pragma once
// Options that size and tune a visibility cache, shared by `cache build` and `bench ...`.

#include <string>

#include "commands.h"
#include "viscache/cache/visibility_cache.h"

namespace viscache::cli {

/// The ranges --records, --map-res and --alpha accept (and bench parameters' lists).
inline constexpr uint32_t kMaxRecordsOption = 10000000;
inline constexpr int kMinMapResolutionOption = 8, kMaxMapResolutionOption = 1024;

struct CacheOptions {
    uint32_t records = 0;    ///< --records (0: from --cache-memory, else 4000)
    std::string memory;      ///< --cache-memory BYTES with K/M/G suffixes
    int mapResolution = 128; ///< --map-res
    float alpha = 0.5f;      ///< --alpha
};

/// Adds --records, --cache-memory, --map-res and --alpha.
void addCacheOptions(CLI::App& cmd, CacheOptions& options);
/// The cache configuration the options describe; Error for bad values.
CacheConfig cacheConfig(const CacheOptions& options);
/// Parses "512M", "2G", "1500000" (K/M/G are powers of 1024); Error naming the value.
size_t parseByteSize(const std::string& text);

}  // namespace viscache::cli
