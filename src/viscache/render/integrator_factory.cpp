#include "viscache/render/integrator_factory.h"

#include "viscache/render/cache_path_tracer.h"
#include "viscache/util/error.h"

namespace viscache {

std::optional<IntegratorKind> parseIntegratorKind(const std::string& name) {
    if (name == "path") return IntegratorKind::kPath;
    if (name == "cache-path") return IntegratorKind::kCachePath;
    if (name == "ir") return IntegratorKind::kInstantRadiosity;
    return std::nullopt;
}

InstantRadiositySettings irSettingsFor(const VplChoices& choices, const PathTracerSettings& path,
                                       const SamplerDesc& sampler, int mapResolution,
                                       int refineSteps) {
    InstantRadiositySettings s;
    s.vplPaths = choices.paths;
    s.clamp = choices.clamp;
    s.visibility = choices.visibility;
    s.pixelEnd = choices.pixelEnd;
    s.sampler = sampler;
    s.maxDepth = path.maxDepth;
    s.sampleSpacing = path.sampleSpacing;
    s.mapResolution = mapResolution;
    s.refineSteps = refineSteps < 0 ? 1 : refineSteps;
    return s;
}

const PathTracer* pathTracerOf(const Integrator& integrator) {
    if (const auto* cachePath = dynamic_cast<const CachePathTracer*>(&integrator))
        return &cachePath->tracer();
    return dynamic_cast<const PathTracer*>(&integrator);
}

std::unique_ptr<Integrator> makeIntegrator(const IntegratorSettings& settings,
                                           const EmbreeScene& accel,
                                           const PerspectiveCamera& camera, VisibilityCache* cache,
                                           uint64_t seed) {
    if (settings.needsCache() && !cache)
        throw Error("this integrator renders from a visibility cache, and none was given");
    switch (settings.kind) {
        case IntegratorKind::kPath:
            return std::make_unique<PathTracer>(accel, camera, settings.path);
        case IntegratorKind::kCachePath: {
            CachePathSettings cs;
            cs.path = settings.path;
            cs.backend = settings.backend;
            cs.refineSteps = settings.refineSteps;
            return std::make_unique<CachePathTracer>(accel, camera, *cache, cs, seed);
        }
        case IntegratorKind::kInstantRadiosity:
            return std::make_unique<InstantRadiosity>(
                accel, camera, settings.ir, settings.needsCache() ? cache : nullptr, seed);
    }
    throw Error("unknown integrator kind");
}

}  // namespace viscache
