#pragma once
// The lane kernels of instant radiosity's tile shading (InstantRadiosity::shade): loops over
// a tile's pixels for one VPL, in Highway vectors as wide as the CPU has (dynamic dispatch,
// util/simd.h). Arrays hold one float per pixel and are padded to a whole number of chunks
// of kIrChunk pixels, which every target's vector width divides.

#include <cstdint>

#include "viscache/util/frame.h"
#include "viscache/util/math.h"

namespace viscache {

/// Pixels per chunk: the unit of the lit-chunk flags and of the arrays' padding.
inline constexpr int kIrChunk = 16;

/// A tile's shading points as structure of arrays: positions, shading normals and
/// geometric normals, `count` entries (a multiple of kIrChunk).
struct TileGeometry {
    const float *px, *py, *pz, *nx, *ny, *nz, *gx, *gy, *gz;
    int count;
};

/// A VPL as the geometry term sees it: position, shading and geometric normal.
struct VplGeometry {
    Vec3 p, n, ng;
};

/// The clamped geometry term of each pixel towards the VPL, zero where either side faces
/// away: G = cos_x cos_y / (d^2 max(d^2, minDistanceSquared)) with cos_x = n_x . d and
/// cos_y = -n_y . d for d = y - x unnormalised (both geometric normals must agree).
/// lit[c] tells whether chunk c has a pixel with G > 0; returns whether any has.
bool geometryTerms(const TileGeometry& tile, const VplGeometry& vpl, float minDistanceSquared,
                   float* G, uint8_t* lit);

/// (ux, uy, uz)[i] = normalize(target - p[i]) for `count` points (a multiple of kIrChunk):
/// the directions from the pixels towards a VPL, or from a VPL towards them negated.
void directionsTowards(const float* px, const float* py, const float* pz, int count, Vec3 target,
                       float* ux, float* uy, float* uz);

/// (lx, ly, lz)[i] = frame.toLocal((x, y, z)[i]) for `count` directions (a multiple of
/// kIrChunk).
void toLocal(const float* x, const float* y, const float* z, int count, const Frame& frame,
             float* lx, float* ly, float* lz);

/// The k < count whose pixel pixels[k] (k itself where `pixels` is null) is lit (GV > 0),
/// in order, into `which`, and their GV into `gv`; returns how many. Both outputs need room
/// for `count` entries (the lanes store whole vectors, but never past that).
int litAmong(const float* GV, const int32_t* pixels, int count, int32_t* which, float* gv);

/// GV[i] = G[i] * max(0, V[i]), 0 where that is not positive (or NaN): G times the
/// visibility, for `count` pixels (a multiple of kIrChunk).
void visibleGeometry(const float* G, const float* V, int count, float* GV);

/// One VPL's visibility from the pixels' end: visibility[i] = answers[record[i]] for `count`
/// pixels (a multiple of kIrChunk), -1 where that is negative (not captured), and
/// litLeft[i] = G[i] there, else 0 (the lit pixels left to the VPL's own records).
/// answered[i] grows by 1 where a lit pixel (G[i] > 0) got an answer; leftChunks[c] tells
/// whether chunk c holds a pixel left. Returns how many pixels are left.
int pixelEndVisibility(const int32_t* record, const float* answers, const float* G, int count,
                       float* visibility, float* litLeft, float* answered, uint8_t* leftChunks);

/// Adds colour * GV[i] * weight[i] to (r, g, b)[i]: a Lambertian VPL's light on Lambertian
/// pixels (weight 1 for them, 0 for the others), `count` a multiple of kIrChunk.
void accumulateWeighted(const float* GV, const float* weight, Color colour, int count, float* r,
                        float* g, float* b);

}  // namespace viscache
