#pragma once
// Writing measurement reports and the statistics they need.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace viscache {
class Integrator;
struct CacheBackendSettings;
}

namespace viscache::cli {

/// How `integrator` splits its paths, as reports give it: `split` (the count, or "auto"),
/// `split_count` (the count it takes now) and, for auto, `split_estimates`.
nlohmann::json splitReport(const Integrator& integrator);

/// What a cache-path render's cached backend was set to, as reports give it, under the
/// names of `render`'s options: `cache_from_bounce`, `lookup`, `checked_bounces`,
/// `gap_scale` and `cache_shadow_rays`.
nlohmann::json cacheBackendReport(const CacheBackendSettings& backend);

/// Writes `report` to `path` (standard output for "" or "-"); Error if it cannot. Adds
/// `isa`, the SIMD target the kernels ran on (simdTarget), to every report.
void writeJsonReport(const nlohmann::json& report, const std::string& path);

/// The p-quantile (0..1) of `values` with linear interpolation (0 for an empty list).
double quantile(std::vector<double> values, double p);
inline double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

}  // namespace viscache::cli
