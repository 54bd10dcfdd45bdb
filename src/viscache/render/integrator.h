#pragma once
// An integrator is a per-sample kernel driven by the progressive driver (Tungsten's split).

#include <cstddef>
#include <string>

#include "viscache/util/math.h"
#include "viscache/util/rng.h"

namespace viscache {

/// Estimates radiance for camera samples. `samplePixel` is called concurrently from many
/// threads and must not modify shared state except through atomics.
class Integrator {
public:
    virtual ~Integrator() = default;
    /// Called between passes on one thread (later integrators refine their caches here).
    virtual void beginPass(int pass) { (void)pass; }
    /// One radiance sample through continuous raster position (px, py).
    virtual Color samplePixel(float px, float py, Rng& rng) const = 0;
    /// `count` samples at raster positions raster[i] with generators rngs[i] (a tile's
    /// pixels): integrators that profit from batches override it; the same samples as
    /// samplePixel either way.
    virtual void sampleBatch(const Vec2* raster, size_t count, Rng* rngs, Color* out) const {
        for (size_t i = 0; i < count; ++i) out[i] = samplePixel(raster[i].x, raster[i].y, rngs[i]);
    }
    /// Name for messages and metadata ("path", ...).
    virtual std::string name() const = 0;
};

}  // namespace viscache
