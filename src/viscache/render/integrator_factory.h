#pragma once
// The integrators by name, made from one settings struct: what `render`, `compare` and the
// library's API choose from.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "viscache/accel/embree_scene.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/render/cache_backend.h"
#include "viscache/render/instant_radiosity.h"
#include "viscache/render/integrator.h"
#include "viscache/render/path_tracer.h"
#include "viscache/scene/camera.h"

namespace viscache {

enum class IntegratorKind { kPath, kCachePath, kInstantRadiosity };

/// "path", "cache-path" or "ir"; nullopt for any other name.
std::optional<IntegratorKind> parseIntegratorKind(const std::string& name);

/// Which integrator, and the settings of each.
struct IntegratorSettings {
    IntegratorKind kind = IntegratorKind::kPath;
    PathTracerSettings path;       ///< path and cache-path: max depth, sample spacing, split
    CacheBackendSettings backend;  ///< cache-path: the bounces the cache answers, and how
    /// cache-path: refinement steps between passes (negative: as many as RefinementBudget
    /// grants).
    int refineSteps = -1;
    InstantRadiositySettings ir;  ///< ir, all of it (its max depth and sampler included)

    /// cache-path, and ir with cache visibility, render from a visibility cache.
    bool needsCache() const {
        return kind == IntegratorKind::kCachePath || (kind == IntegratorKind::kInstantRadiosity &&
                                                      ir.visibility == VplVisibility::kCache);
    }
};

/// What a front end (the command line, the viewer, the API) lets a user choose of `ir`; the
/// rest of its settings follows from the camera paths' (irSettingsFor).
struct VplChoices {
    int paths = 500;  ///< light paths per frame
    float clamp = kDefaultVplClamp;
    VplVisibility visibility = VplVisibility::kExact;
    bool pixelEnd = true;  ///< cache mode: InstantRadiositySettings::pixelEnd
};

/// ir's settings for `choices`, for camera paths as deep as `path`'s with its ray
/// differentials (sample spacing), pixel streams from `sampler`, shadow maps as fine as the
/// cache's maps (`mapResolution`) and `refineSteps` cache refinement steps per frame
/// (negative, cache-path's "about a share of the time": 1).
InstantRadiositySettings irSettingsFor(const VplChoices& choices, const PathTracerSettings& path,
                                       const SamplerDesc& sampler, int mapResolution,
                                       int refineSteps);

/// The path tracer that `integrator` traces its paths with (`path` itself, cache-path's
/// over the cache), or null (ir): what reports read its split count from.
const PathTracer* pathTracerOf(const Integrator& integrator);

/// The integrator `settings` describe, over `accel` and `camera` (both must outlive it).
/// `cache` must be given (and outlive it) where settings.needsCache(); the integrator refines
/// it. Elsewhere it is not used.
std::unique_ptr<Integrator> makeIntegrator(const IntegratorSettings& settings,
                                           const EmbreeScene& accel,
                                           const PerspectiveCamera& camera, VisibilityCache* cache,
                                           uint64_t seed);

}  // namespace viscache
