#pragma once
// Rendering a few passes into a film, and comparing films, for integrator tests.

#include "viscache/render/film.h"
#include "viscache/render/integrator.h"

namespace viscache::test {

/// `spp` progressive passes of `integrator` into a fresh width x height film.
Film renderPasses(Integrator& integrator, int width, int height, int spp, uint64_t seed,
                  const PixelFilter& filter = PixelFilter(),
                  FilterSampling sampling = FilterSampling::kSplat);

/// Root-mean-square difference of two films' pixel means over all channels.
double rmseBetween(const Film& a, const Film& b);

/// Per-channel mean of a film's pixels.
Color meanOf(const Film& film);

}  // namespace viscache::test
