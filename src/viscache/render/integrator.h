#pragma once
// An integrator is a per-sample kernel driven by the progressive driver (Tungsten's split).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "viscache/util/math.h"
#include "viscache/util/rng.h"

namespace viscache {

class Film;
class FrameRefinement;

/// Estimates radiance for camera samples. `samplePixel` is called concurrently from many
/// threads and must not modify shared state except through atomics.
class Integrator {
public:
    virtual ~Integrator() = default;
    /// Called between passes on one thread (later integrators refine their caches here).
    virtual void beginPass(int pass) { (void)pass; }
    /// Called after each pass on one thread, before anyone reads what the pass left behind
    /// (cache-path hands its lookups' utility to the cache here).
    virtual void endPass(int pass) { (void)pass; }
    /// The camera moved between passes (a viewer): what the integrator adapted to the old
    /// view (cache-path's refinement schedule) starts over.
    virtual void viewChanged() {}
    /// Integrators that shade whole frames at once (instant radiosity: many pixels against
    /// many VPLs, blocked) add one sample to every pixel of `film` for pass `pass` (pixel RNGs
    /// seeded from `seed`, the pixel and the pass) and return true; samples that are not
    /// finite are dropped and counted in `nonFinite`. The default returns false: the driver
    /// then calls samplePixel per pixel.
    virtual bool renderPass(int pass, uint64_t seed, Film& film,
                            std::atomic<uint64_t>& nonFinite) {
        (void)pass;
        (void)seed;
        (void)film;
        (void)nonFinite;
        return false;
    }
    /// One radiance sample through continuous raster position (px, py).
    virtual Color samplePixel(float px, float py, Rng& rng) const = 0;
    /// `count` samples at raster positions raster[i] with generators rngs[i] (a tile's
    /// pixels): integrators that profit from batches override it; the same samples as
    /// samplePixel either way.
    virtual void sampleBatch(const Vec2* raster, size_t count, Rng* rngs, Color* out) const {
        for (size_t i = 0; i < count; ++i) out[i] = samplePixel(raster[i].x, raster[i].y, rngs[i]);
    }
    /// The cache refinement it runs between passes, or null (no cache, or one it does not
    /// refine): what a viewer shows of it.
    virtual const FrameRefinement* refinement() const { return nullptr; }
    /// Name for messages and metadata ("path", ...).
    virtual std::string name() const = 0;
};

}  // namespace viscache
