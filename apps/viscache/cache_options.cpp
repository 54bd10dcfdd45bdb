#include "cache_options.h"

#include <cctype>
#include <cstdlib>

#include "viscache/util/error.h"

namespace viscache::cli {

void addCacheOptions(CLI::App& cmd, CacheOptions& o) {
    auto* records = cmd.add_option("--records", o.records, "Cache capacity in records (default 4000)")
                        ->check(CLI::Range(1u, kMaxRecordsOption));
    cmd.add_option("--cache-memory", o.memory,
                   "Cache capacity as a memory budget in bytes (K, M, G suffixes: 1024-based)")
        ->excludes(records);
    cmd.add_option("--map-res", o.mapResolution, "Paraboloid map resolution R (R x R texels)")
        ->check(CLI::Range(kMinMapResolutionOption, kMaxMapResolutionOption))
        ->capture_default_str();
    cmd.add_option("--alpha", o.alpha, "Importance weight of correlation against utility")
        ->check(CLI::Range(0.0f, 1.0f))
        ->capture_default_str();
}

size_t parseByteSize(const std::string& text) {
    size_t i = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    std::string suffix = text.substr(i);
    double factor = 1.0;
    if (suffix == "K" || suffix == "k" || suffix == "KiB") factor = 1024.0;
    else if (suffix == "M" || suffix == "m" || suffix == "MiB") factor = 1024.0 * 1024.0;
    else if (suffix == "G" || suffix == "g" || suffix == "GiB") factor = 1024.0 * 1024.0 * 1024.0;
    else if (!suffix.empty() && suffix != "B") i = 0;
    if (i == 0)
        throw UsageError("--cache-memory " + text + ": expected a byte count such as 800M or 2G");
    double value = std::strtod(text.substr(0, i).c_str(), nullptr) * factor;
    if (value > 1e15) throw UsageError("--cache-memory " + text + ": too large");
    return size_t(value);
}

CacheConfig cacheConfig(const CacheOptions& o) {
    CacheConfig config;
    config.mapResolution = o.mapResolution;
    config.alpha = o.alpha;
    if (!o.memory.empty()) {
        size_t budget = parseByteSize(o.memory);
        config.capacity = VisibilityCache::capacityForBudget(budget, o.mapResolution);
        if (config.capacity == 0)
            throw UsageError("--cache-memory " + o.memory + ": not enough for one record of " +
                        std::to_string(VisibilityCache::bytesPerRecord(o.mapResolution)) + " bytes");
    } else if (o.records > 0) {
        config.capacity = o.records;
    }
    return config;
}

}  // namespace viscache::cli
