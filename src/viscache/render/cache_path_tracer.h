#pragma once
// `cache-path` (SPEC 8): the path tracer over the cached backend, refining the cache between
// progressive passes (paper 4.2).

#include <chrono>
#include <memory>

#include "viscache/render/cache_backend.h"
#include "viscache/render/frame_refinement.h"
#include "viscache/render/path_tracer.h"
#include "viscache/render/refinement_budget.h"

namespace viscache {

/// Settings of cache-path beyond the path tracer's.
struct CachePathSettings {
    PathTracerSettings path;
    CacheBackendSettings backend;
    /// Refinement steps between passes; negative: as many as RefinementBudget grants (a
    /// tenth of the render time while the cache adapts to the view, less as it stays).
    int refineSteps = -1;
    float utilityDecay = 0.5f;  ///< utility is multiplied by this after each pass's steps
};

/// Path tracing whose extensions from bounce b on come from the visibility cache. Its paths
/// split (PathTracerSettings::splitCount) at the first bounce the cache answers unchecked
/// (CacheBackendSettings::firstUncheckedBounce, whatever path.splitBounce says): the cache
/// makes those bounces cheap, so each camera ray and its exact or checked first bounces
/// serve several of them.
class CachePathTracer : public Integrator {
public:
    /// Continuations per path where path.splitCount leaves it to the integrator (0): the
    /// automatic count (kAutoSplit), since the best fixed count differs by scene (bedroom 3-4,
    /// classroom 2) and the automatic one finds it (docs/design.md). A fixed count renders the
    /// same image for the same seed; the automatic one depends on the machine's timing.
    static constexpr int kDefaultSplitCount = PathTracerSettings::kAutoSplit;

    /// `cache` is used and refined in place; it, `accel` and `camera` must outlive this.
    CachePathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                    VisibilityCache& cache, const CachePathSettings& settings, uint64_t seed);

    /// Runs the refinement steps (from the second pass on) and refreshes the lookup grid.
    void beginPass(int pass) override;
    /// Hands the pass's utility to the cache.
    void endPass(int pass) override;
    /// Automatic refinement adapts the cache to the new view at its full share again.
    void viewChanged() override {
        m_budget.viewChanged();
        m_tracer.viewChanged();
    }
    Color samplePixel(float px, float py, Rng& rng) const override {
        return m_tracer.samplePixel(px, py, rng);
    }
    void sampleBatch(const Vec2* raster, size_t count, Rng* rngs, Color* out) const override {
        m_tracer.sampleBatch(raster, count, rngs, out);
    }
    std::string name() const override { return "cache-path"; }
    /// The path tracer over the cache (its split count: PathTracer::splitCount).
    const PathTracer& tracer() const { return m_tracer; }
    const FrameRefinement* refinement() const override { return &m_refinement; }

    /// Seconds spent refining so far (to keep it a small share of the render).
    double refineSeconds() const { return m_refinement.seconds(); }
    /// What the cached lookups cost so far (CacheBackend::lookupStats).
    LookupStats lookupStats() const { return m_backend.lookupStats(); }
    /// The settings it renders with, as given to the constructor.
    const CachePathSettings& settings() const { return m_settings; }

private:
    /// The path tracer's settings, with cache-path's splitting.
    static PathTracerSettings tracerSettings(const CachePathSettings& settings);

    CachePathSettings m_settings;
    FrameRefinement m_refinement;
    RefinementBudget m_budget;
    CacheBackend m_backend;
    PathTracer m_tracer;
    std::chrono::steady_clock::time_point m_passStart;
    // The last pass's own time (not the wall time between passes: `compare` renders other
    // methods in between), which sizes the default refinement.
    double m_lastPassSeconds = 0.0;
};

}  // namespace viscache
