// Instant radiosity's tile shading (InstantRadiosity::shade): every pixel of a tile against
// each VPL in turn, so a VPL's shadow map or records are fetched from memory once per tile.
// Per VPL: the geometry terms in lanes (render/ir_lanes), G times visibility from the mode's
// source, then the light, Lambertian pixels in lanes and the rest through their BSDFs.
#include <algorithm>
#include <cstddef>
#include <new>
#include <optional>
#include <vector>

#include "viscache/render/instant_radiosity.h"
#include "viscache/render/ir_lanes.h"
#include "viscache/render/record_answers.h"
#include "viscache/scene/lobe_mix.h"

namespace viscache {

static_assert(RecordAnswers::kChunk == kIrChunk, "the memo's chunks are the lit chunks");
static_assert(kIrChunk % kCombineLanes == 0);

/// A tile's pixels as structure of arrays, reused by each thread from tile to tile; padded
/// to whole chunks (kIrChunk) with pixels at the origin with zero normals (their G is 0).
struct InstantRadiosity::Tile {
    std::vector<float> px, py, pz, nx, ny, nz, gx, gy, gz, G, GV, visibility, dr, dg, db,
        lambertian;
    std::vector<Color> glossy;  // other pixels: sum of f_x f_y Phi G V (dr, dg, db: of G V)
    std::vector<int32_t> active, glossyPixels;
    // The glossy pixels' positions (padded to whole chunks), and the directions from them,
    // or from every pixel, towards the VPL at hand (directionsTowards).
    std::vector<float> glossyX, glossyY, glossyZ, ux, uy, uz;
    int glossyPadded = 0;
    std::vector<int32_t> litGlossy;  // the glossy pixels (indices into glossyPixels) a VPL lights
    std::vector<float> litGV;        // and their GV
    std::vector<uint8_t> litChunks;  // per kIrChunk pixels: some pixel is lit
    /// Room for a LobeMix (built in place: its lobes point into it, so it never moves).
    struct LobeMixStorage {
        alignas(LobeMix) std::byte bytes[sizeof(LobeMix)];
    };
    std::vector<LobeMixStorage> lobeStorage;  // per glossy pixel
    std::vector<const LobeMix*> lobes;        // per pixel: its BSDF's lobes, null if none
    RecordAnswers answers;                    // cache mode: records' answers for the tile
    PixelEndAnswers pixelEnd;                 // cache mode: the pixels' own records' answers
    std::vector<float> fromPixels;            // cache mode: one VPL's answers from pixelEnd
    std::vector<float> litLeft;               // and G where they have none, else 0
    int count = 0;                            // pixels
    int padded = 0;                           // pixels rounded up to whole chunks

    // A glossy pixel's BSDF is evaluated for the VPLs that light it a batch at a time, in
    // lanes: per glossy pixel (index into glossyPixels) up to kBsdfLanes pairs, each a world
    // direction towards the VPL and the light it brings there (f_y Phi G V, or its Lambertian
    // colour times G V), summed through the pixel's BSDF when the batch is full or the tile
    // ends (flushPairs).
    static constexpr int kPairs = kBsdfLanes;
    std::vector<float> pairX, pairY, pairZ, pairR, pairG, pairB;
    std::vector<int> pairCount;
    // One batch of directions in a BSDF's local frame and its values (pairs, glossy VPLs).
    std::vector<float> bx, by, bz, fr, fg, fb;
    std::vector<int32_t> batchPixel;

    /// Loads `n` shading points (n > 0), their glossy BSDFs built once for the frame.
    void load(const ShadingPoint* points, int n) {
        count = n;
        padded = (n + kIrChunk - 1) / kIrChunk * kIrChunk;
        for (auto* v : {&px, &py, &pz, &nx, &ny, &nz, &gx, &gy, &gz, &G, &GV, &visibility, &dr, &dg,
                        &db, &lambertian, &fromPixels, &litLeft})
            v->assign(size_t(padded), 0.0f);
        glossy.assign(size_t(padded), Color());
        active.resize(size_t(padded));
        glossyPixels.clear();
        litChunks.resize(size_t(padded / kIrChunk));
        for (int i = 0; i < n; ++i) {
            const ShadingPoint& s = points[i];
            px[i] = s.p.x, py[i] = s.p.y, pz[i] = s.p.z;
            nx[i] = s.ns.x, ny[i] = s.ns.y, nz[i] = s.ns.z;
            gx[i] = s.ng.x, gy[i] = s.ng.y, gz[i] = s.ng.z;
            lambertian[i] = s.lambertian ? 1.0f : 0.0f;
            if (!s.lambertian) glossyPixels.push_back(i);
        }
        // Glossy pixels' BSDFs are evaluated for every VPL: their textures once per frame.
        lobeStorage.resize(glossyPixels.size());
        lobes.assign(size_t(padded), nullptr);
        for (size_t g = 0; g < glossyPixels.size(); ++g) {
            const ShadingPoint& s = points[glossyPixels[g]];
            auto* mix = new (lobeStorage[g].bytes) LobeMix(!s.material->isTransmissive());
            if (s.material->lobes(s.uv, s.woLocal, mix)) lobes[size_t(glossyPixels[g])] = mix;
        }
        glossyPadded = int((glossyPixels.size() + kIrChunk - 1) / kIrChunk * kIrChunk);
        for (auto* v : {&glossyX, &glossyY, &glossyZ}) v->assign(size_t(glossyPadded), 0.0f);
        for (size_t g = 0; g < glossyPixels.size(); ++g) {
            const Vec3 p = points[glossyPixels[g]].p;
            glossyX[g] = p.x, glossyY[g] = p.y, glossyZ[g] = p.z;
        }
        for (auto* v : {&ux, &uy, &uz}) v->resize(size_t(std::max(padded, glossyPadded)));
        litGlossy.resize(glossyPixels.size());
        litGV.resize(size_t(padded));  // litAmong over the glossy pixels or the whole tile
        const size_t pairs = glossyPixels.size() * kPairs;
        for (auto* v : {&pairX, &pairY, &pairZ, &pairR, &pairG, &pairB}) v->resize(pairs);
        pairCount.assign(glossyPixels.size(), 0);
        glossyIndex.assign(size_t(padded), -1);
        for (size_t g = 0; g < glossyPixels.size(); ++g)
            glossyIndex[size_t(glossyPixels[g])] = int(g);
        const size_t batch = size_t(std::max(padded, kPairs));
        for (auto* v : {&bx, &by, &bz, &fr, &fg, &fb}) v->resize(batch);
        batchPixel.resize(batch);
    }
    std::vector<int> glossyIndex;   // per pixel: its index into glossyPixels, -1 if Lambertian
    std::vector<int> pendingPixel;  // a glossy VPL's glossy pixels, waiting for the batch
    std::vector<Color> pendingLight;

    /// Light `w` arriving at glossy pixel glossyPixels[g] from world direction `dir`, to go
    /// through its BSDF with the pixel's next batch.
    void addPair(const ShadingPoint* points, int g, Vec3 dir, Color w) {
        const size_t k = size_t(g) * kPairs + size_t(pairCount[size_t(g)]);
        pairX[k] = dir.x, pairY[k] = dir.y, pairZ[k] = dir.z;
        pairR[k] = w.r, pairG[k] = w.g, pairB[k] = w.b;
        if (++pairCount[size_t(g)] == kPairs) flushPairs(points, g);
    }
    /// Glossy pixel g's pairs through its BSDF, into its sum.
    void flushPairs(const ShadingPoint* points, int g) {
        const int n = pairCount[size_t(g)];
        if (n == 0) return;
        const int i = glossyPixels[size_t(g)];
        const ShadingPoint& s = points[i];
        const size_t base = size_t(g) * kPairs;
        static_assert(kPairs % kIrChunk == 0);
        ::viscache::toLocal(&pairX[base], &pairY[base], &pairZ[base], kPairs, s.frame, bx.data(),
                            by.data(), bz.data());
        // Padding: a direction along the normal, carrying nothing.
        for (int k = n; k < kPairs; ++k)
            bx[size_t(k)] = 0.0f, by[size_t(k)] = 0.0f, bz[size_t(k)] = 1.0f;
        evaluate(s, lobes[size_t(i)], s.woLocal, kPairs);
        Color sum;
        for (int k = 0; k < n; ++k)
            sum += Color(fr[size_t(k)] * pairR[base + k], fg[size_t(k)] * pairG[base + k],
                         fb[size_t(k)] * pairB[base + k]);
        glossy[size_t(i)] += sum;
        pairCount[size_t(g)] = 0;
    }
    /// The BSDF (lobes, or the material's own eval where it has none) for the first n
    /// directions of the batch arrays (n a multiple of kBsdfLanes), into fr, fg, fb.
    void evaluate(const ShadingPoint& s, const LobeMix* mix, Vec3 wo, int n) {
        evaluateAt(mix, s.material, s.uv, wo, n);
    }
    void evaluateAt(const LobeMix* mix, const Material* material, const TexCoord& uv, Vec3 wo,
                    int n) {
        if (mix) {
            mix->evalBatch(wo, DirectionBatch{bx.data(), by.data(), bz.data(), n},
                           ColorBatch{fr.data(), fg.data(), fb.data()});
            return;
        }
        for (int k = 0; k < n; ++k) {
            const Color f =
                material->eval(uv, wo, Vec3(bx[size_t(k)], by[size_t(k)], bz[size_t(k)]));
            fr[size_t(k)] = f.r, fg[size_t(k)] = f.g, fb[size_t(k)] = f.b;
        }
    }
    TileGeometry geometry() const {
        return {px.data(), py.data(), pz.data(), nx.data(), ny.data(),
                nz.data(), gx.data(), gy.data(), gz.data(), padded};
    }
};

void InstantRadiosity::shade(const ShadingPoint* points, int count, Color* out) const {
    if (count == 0) return;  // a tile of background
    static thread_local Tile tile;
    tile.load(points, count);
    const bool cacheMode =
        m_settings.visibility == VplVisibility::kCache && !m_settings.assumeVisible;
    if (cacheMode) tile.answers.reset(tile.padded);
    if (cacheMode && m_unseen.count() > 0)
        tile.pixelEnd.compute(*m_cache, m_refinement->grid(), m_unseen, tile.px.data(),
                              tile.py.data(), tile.pz.data(), tile.gx.data(), tile.gy.data(),
                              tile.gz.data(), count, tile.padded);
    const TileGeometry geometry = tile.geometry();
    uint64_t uncaptured = 0;
    for (const uint32_t v : m_vplOrder) {
        const Vpl& vpl = m_vpls[v];
        // A VPL that lights none of the tile's pixels asks nothing (and evicts no answers).
        if (!geometryTerms(geometry, {vpl.p, vpl.frame.n, vpl.ng}, m_minDistanceSquared,
                           tile.G.data(), tile.litChunks.data()))
            continue;
        if (m_settings.assumeVisible) {
            allVisible(tile);
        } else {
            switch (m_settings.visibility) {
                case VplVisibility::kCache:
                    uncaptured += cacheVisibility(v, tile);
                    break;
                case VplVisibility::kExact:
                    rayVisibility(v, tile);
                    break;
                case VplVisibility::kShadowMap:
                    shadowMapVisibility(v, tile);
                    break;
            }
        }
        addVplLight(v, points, count, tile);
    }
    for (size_t g = 0; g < tile.glossyPixels.size(); ++g) tile.flushPairs(points, int(g));
    if (uncaptured) m_uncaptured.fetch_add(uncaptured, std::memory_order_relaxed);
    if (cacheMode && m_unseen.count() > 0) tile.pixelEnd.creditUtility(*m_cache);
    for (int i = 0; i < count; ++i)
        out[i] = points[i].diffuse * Color(tile.dr[i], tile.dg[i], tile.db[i]) +
                 points[i].beta * tile.glossy[i];
}

uint64_t InstantRadiosity::cacheVisibility(uint32_t v, Tile& tile) const {
    // None of the VPL's records sees it: the pixels' own records answer, and the VPL's
    // records only for the lit pixels whose record does not capture the VPL's direction.
    const int32_t unseen = m_unseen.index.empty() ? -1 : m_unseen.index[v];
    if (unseen >= 0 && !answerFromPixels(tile, unseen)) {
        visibleGeometry(tile.G.data(), tile.fromPixels.data(), tile.padded, tile.GV.data());
        return 0;
    }
    // The records' answers for the lit chunks, combined over the tile.
    if (!m_settings.reuseRecordAnswers) tile.answers.forget();
    const AssignedRecords& records = m_records[v];
    const float* rows[kAssignedRecords] = {};
    const TargetBatch targets{tile.px.data(), tile.py.data(), tile.pz.data(), tile.gx.data(),
                              tile.gy.data(), tile.gz.data(), tile.padded};
    for (int r = 0; r < records.count; ++r)
        rows[r] =
            tile.answers.answersFor(*m_cache, records.slot[r], targets, tile.litChunks.data());
    // Unlit pixels (G = 0) read answers of chunks not computed: finite, and unused. Where
    // the pixels' records answered, these pixels count as unlit.
    float utility[kAssignedRecords] = {};
    const int lost =
        combineAssignedAnswers(records, rows, unseen >= 0 ? tile.litLeft.data() : tile.G.data(),
                               tile.padded, tile.visibility.data(), utility);
    if (unseen >= 0) mergePixelAnswers(tile);
    visibleGeometry(tile.G.data(), tile.visibility.data(), tile.padded, tile.GV.data());
    // Utility: the normalised weights with which each record answered (SPEC 5).
    for (int r = 0; r < records.count; ++r)
        if (utility[r] > 0.0f) m_cache->addUtility(records.slot[r], utility[r]);
    return uint64_t(lost);
}

bool InstantRadiosity::answerFromPixels(Tile& tile, int unseen) const {
    // Where some pixel is left, the VPL's own records answer only the chunks that hold one.
    PixelEndAnswers& pixelEnd = tile.pixelEnd;
    return pixelEndVisibility(pixelEnd.record.data(), pixelEnd.answersFor(unseen), tile.G.data(),
                              tile.padded, tile.fromPixels.data(), tile.litLeft.data(),
                              pixelEnd.answered.data(), tile.litChunks.data()) > 0;
}

void InstantRadiosity::mergePixelAnswers(Tile& tile) const {
    for (size_t i = 0; i < size_t(tile.padded); ++i)
        if (tile.fromPixels[i] >= 0.0f) tile.visibility[i] = tile.fromPixels[i];
}

namespace {

/// Lit pixels of the tile (G > 0) packed in batches of up to kMaxBatch for a visibility
/// source's vectorised loops: `visibility(x, n, count, V)` answers a batch of positions and
/// geometric normals; GV becomes G times the answers (0 where unlit).
template <typename Source>
void packedVisibility(const float* px, const float* py, const float* pz, const float* gx,
                      const float* gy, const float* gz, const float* G, int padded, int* active,
                      float* GV, Source&& visibility) {
    alignas(64) float ax[kMaxBatch], ay[kMaxBatch], az[kMaxBatch], anx[kMaxBatch], any[kMaxBatch],
        anz[kMaxBatch], V[kMaxBatch];
    int lit = 0;
    for (int i = 0; i < padded; ++i) {
        GV[i] = 0.0f;
        if (G[i] > 0.0f) active[lit++] = i;
    }
    for (int b0 = 0; b0 < lit; b0 += kMaxBatch) {
        const int n = std::min(kMaxBatch, lit - b0);
        const int* act = active + b0;
        for (int k = 0; k < n; ++k) {
            const int i = act[k];
            ax[k] = px[i], ay[k] = py[i], az[k] = pz[i];
            anx[k] = gx[i], any[k] = gy[i], anz[k] = gz[i];
        }
        visibility(TargetBatch{ax, ay, az, anx, any, anz, n}, V);
        for (int k = 0; k < n; ++k) {
            const float gv = G[act[k]] * std::max(0.0f, V[k]);
            GV[act[k]] = gv > 0.0f ? gv : 0.0f;
        }
    }
}

}  // namespace

void InstantRadiosity::rayVisibility(uint32_t v, Tile& tile) const {
    const Vpl& vpl = m_vpls[v];
    packedVisibility(tile.px.data(), tile.py.data(), tile.pz.data(), tile.gx.data(), tile.gy.data(),
                     tile.gz.data(), tile.G.data(), tile.padded, tile.active.data(), tile.GV.data(),
                     [&](const TargetBatch& b, float* V) {
                         // One stream per batch: the rays share their end, so Embree traces them in
                         // packets.
                         Ray rays[kMaxBatch];
                         bool blocked[kMaxBatch];
                         for (int k = 0; k < b.count; ++k) {
                             const Vec3 x(b.x[k], b.y[k], b.z[k]), g(b.nx[k], b.ny[k], b.nz[k]);
                             const Vec3 d = vpl.p - x;
                             const float dist = length(d);
                             rays[k] = m_accel.shadowRay(x, g, d / dist, dist, 1e-3f);
                         }
                         m_accel.occludedStream(rays, size_t(b.count), blocked, true);
                         for (int k = 0; k < b.count; ++k)
                             V[k] = rays[k].tMax <= 0.0f || !blocked[k] ? 1.0f : 0.0f;
                     });
}

void InstantRadiosity::shadowMapVisibility(uint32_t v, Tile& tile) const {
    const DistanceMap map{&m_maps[v * m_mapLayout->paddedCount()],
                          uint32_t(m_mapLayout->paddedSide())};
    packedVisibility(tile.px.data(), tile.py.data(), tile.pz.data(), tile.gx.data(), tile.gy.data(),
                     tile.gz.data(), tile.G.data(), tile.padded, tile.active.data(), tile.GV.data(),
                     [&](const TargetBatch& b, float* V) {
                         mapSeesBatch(*m_mapLayout, map, m_vpls[v].p, m_mapFrames[v], b, V);
                     });
}

void InstantRadiosity::allVisible(Tile& tile) const {
    std::fill(tile.visibility.begin(), tile.visibility.end(), 1.0f);
    visibleGeometry(tile.G.data(), tile.visibility.data(), tile.padded, tile.GV.data());
}

void InstantRadiosity::addVplLight(uint32_t v, const ShadingPoint* points, int count,
                                   Tile& tile) const {
    const Vpl& vpl = m_vpls[v];
    const float* GV = tile.GV.data();
    const float* lam = tile.lambertian.data();
    const float *ux = tile.ux.data(), *uy = tile.uy.data(), *uz = tile.uz.data();
    if (vpl.lambertian) {
        // Lambertian pairs in lanes (GV is 0 where unlit, lam 0 for glossy pixels); a
        // glossy pixel evaluates its BSDF for the pair.
        const Color c = m_vplColor[v];
        accumulateWeighted(GV, lam, c, tile.padded, tile.dr.data(), tile.dg.data(), tile.db.data());
        if (tile.glossyPixels.empty()) return;
        directionsTowards(tile.glossyX.data(), tile.glossyY.data(), tile.glossyZ.data(),
                          tile.glossyPadded, vpl.p, tile.ux.data(), tile.uy.data(), tile.uz.data());
        const int lit = litAmong(GV, tile.glossyPixels.data(), int(tile.glossyPixels.size()),
                                 tile.litGlossy.data(), tile.litGV.data());
        for (int k = 0; k < lit; ++k) {
            const int g = tile.litGlossy[size_t(k)];
            tile.addPair(points, g, Vec3(ux[g], uy[g], uz[g]), c * tile.litGV[size_t(k)]);
        }
        return;
    }
    // A glossy VPL: its BSDF (built once for the tile) for the lit pixels, a batch at a time.
    const Material* vm = m_scene.materials[vpl.materialId].get();
    std::optional<LobeMix> vplLobes;
    vplLobes.emplace(!vm->isTransmissive());
    if (!vm->lobes(vpl.uv, vpl.woLocal, &*vplLobes)) vplLobes.reset();
    directionsTowards(tile.px.data(), tile.py.data(), tile.pz.data(), tile.padded, vpl.p,
                      tile.ux.data(), tile.uy.data(), tile.uz.data());
    // The lit pixels, their directions from the VPL in its frame (toLocal of the negated
    // direction towards it is the negated toLocal, exactly) in the batch arrays.
    const int n = litAmong(GV, nullptr, count, tile.batchPixel.data(), tile.litGV.data());
    const int padded = (n + kBsdfLanes - 1) / kBsdfLanes * kBsdfLanes;
    float *bx = tile.bx.data(), *by = tile.by.data(), *bz = tile.bz.data();
    for (int k = 0; k < n; ++k) {
        const int i = tile.batchPixel[size_t(k)];
        bx[k] = ux[i], by[k] = uy[i], bz[k] = uz[i];
    }
    toLocal(bx, by, bz, padded, vpl.frame, bx, by, bz);
    for (int k = 0; k < n; ++k) bx[k] = -bx[k], by[k] = -by[k], bz[k] = -bz[k];
    for (int k = n; k < padded; ++k) bx[k] = 0.0f, by[k] = 0.0f, bz[k] = 1.0f;
    tile.evaluateAt(vplLobes ? &*vplLobes : nullptr, vm, vpl.uv, vpl.woLocal, padded);
    for (int k = 0; k < n; ++k) {
        const int i = tile.batchPixel[size_t(k)];
        const float gv = GV[i];
        const Color fy =
            Color(tile.fr[size_t(k)], tile.fg[size_t(k)], tile.fb[size_t(k)]) * vpl.power;
        if (lam[i] > 0.0f) {
            tile.dr[i] += fy.r * gv;
            tile.dg[i] += fy.g * gv;
            tile.db[i] += fy.b * gv;
        } else {
            // The pixel's pairs use the batch arrays too, after this loop has read them.
            tile.pendingPixel.push_back(i);
            tile.pendingLight.push_back(fy * gv);
        }
    }
    for (size_t k = 0; k < tile.pendingPixel.size(); ++k) {
        const int i = tile.pendingPixel[k];
        tile.addPair(points, tile.glossyIndex[size_t(i)], Vec3(ux[i], uy[i], uz[i]),
                     tile.pendingLight[k]);
    }
    tile.pendingPixel.clear();
    tile.pendingLight.clear();
}

}  // namespace viscache
