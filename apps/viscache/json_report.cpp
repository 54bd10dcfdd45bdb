#include "json_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "viscache/render/cache_backend.h"
#include "viscache/render/integrator_factory.h"
#include "viscache/render/path_tracer.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/simd.h"

namespace viscache::cli {

nlohmann::json splitReport(const Integrator& integrator) {
    const PathTracer* tracer = pathTracerOf(integrator);
    const int count = tracer ? tracer->splitCount() : 0;
    nlohmann::json j = {{"split", count == PathTracerSettings::kAutoSplit ? nlohmann::json("auto")
                                                                          : nlohmann::json(count)},
                        {"split_count", tracer ? tracer->splitCountNow() : 0}};
    if (const SplitTuner* tuner = tracer ? tracer->splitTuner() : nullptr) {
        const SplitTuner::Estimates e = tuner->estimates();
        j["split_estimates"] = {{"prefix_variance", e.prefixVariance},
                                {"tail_variance", e.tailVariance},
                                {"prefix_ns_per_sample", 1e9 * e.prefixCost},
                                {"tail_ns_per_continuation", 1e9 * e.tailCost},
                                {"best_count", e.bestCount}};
    }
    return j;
}

nlohmann::json cacheBackendReport(const CacheBackendSettings& backend) {
    return {{"cache_from_bounce", backend.fromBounce},
            {"lookup", lookupModeName(backend.lookup)},
            {"checked_bounces", backend.checkedBounces},
            {"gap_scale", backend.gapScale},
            {"cache_shadow_rays", cachedShadowsName(backend.shadows)}};
}

void writeJsonReport(const nlohmann::json& reportIn, const std::string& path) {
    nlohmann::json report = reportIn;
    report["isa"] = simdTarget();
    if (path.empty() || path == "-") {
        fmt::print("{}\n", report.dump(2));
        return;
    }
    std::ofstream f(path);
    if (!(f << report.dump(2) << "\n")) throw Error(path + ": cannot write the JSON report");
    info("wrote {}", path);
}

double quantile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    double pos = std::clamp(p, 0.0, 1.0) * double(v.size() - 1);
    size_t lo = size_t(pos);
    size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

}  // namespace viscache::cli
