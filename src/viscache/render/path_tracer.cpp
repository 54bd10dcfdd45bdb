#include "viscache/render/path_tracer.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include "viscache/render/shading_side.h"
#include "viscache/render/uv_footprint.h"
#include "viscache/scene/lobe_mix.h"
#include "viscache/util/flag_array.h"
#include "viscache/util/frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {
/// `settings` with the default split count (none) where they leave it to the integrator.
PathTracerSettings withSplit(PathTracerSettings settings) {
    if (settings.splitCount == 0) settings.splitCount = 1;
    return settings;
}
}  // namespace

PathTracer::PathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                       const PathTracerSettings& settings, const VisibilityBackend* backend)
    : m_scene(accel.scene()),
      m_camera(camera),
      m_settings(withSplit(settings)),
      m_lightSampler(accel.scene().lights),
      m_exact(accel),
      m_backend(backend ? backend : &m_exact) {
    for (const auto& light : m_scene.lights)
        if (light->isInfinite()) m_infiniteLights.push_back(light.get());
    if (m_settings.splitCount == PathTracerSettings::kAutoSplit)
        m_tuner = std::make_unique<SplitTuner>(camera.width(), camera.height());
}

void PathTracer::beginPass(int pass) {
    (void)pass;
    m_collecting = m_tuner != nullptr;
}

void PathTracer::endPass(int pass) {
    (void)pass;
    if (m_collecting) m_tuner->update();
    m_collecting = false;
}

void PathTracer::viewChanged() {
    if (m_tuner) m_tuner->reset();
}

int PathTracer::splitCountNow() const { return m_tuner ? m_tuner->count() : m_settings.splitCount; }

namespace {

/// One path in flight: radianceBatch advances all paths of a batch one vertex at a time.
struct PathState {
    Color L, beta{1.0f};
    Vec3 prevP;
    Vec3 prevNg;  // geometric normal at prevP on the side the path left (zero: the camera)
    Vec3 dir;
    bool specularBounce = true;  // the camera ray counts as "specular": emission taken fully
    float bsdfPdf = 0.0f;        // solid-angle pdf of the direction that produced `dir`
    float etaScale = 1.0f;
    float arrival = kInfinity;  // ExtensionQuery::arrival of prevP
    // The share of its camera sample's throughput that splitting left this path: Russian
    // roulette weighs beta * rrScale, so that a split path survives as the unsplit one would.
    float rrScale = 1.0f;
    uint32_t sample = 0;  // the camera sample (batch index) whose radiance this path adds to
    uint32_t rng = 0;     // its random stream: rngs[rng] below the batch size, else a split's
    int depth = 0;
    int specularBounces = 0;  // of those, the ones off delta lobes
    int surfacePasses = 0;
    // The camera sample's raster position: the first hit's ray differentials come from its
    // neighbours, made only where a material filters an image over the footprint.
    Vec2 raster;

    /// The bounce a backend is told (ExtensionQuery::bounce): specular ones do not count, so
    /// that a surface seen in a mirror is shaded as one seen from the camera.
    int cacheBounce() const { return depth - specularBounces; }
};

/// The arrays a batch of paths advances in, kept per thread from batch to batch: the batch
/// loop runs once per tile, and allocating them there cost a dozen allocations per tile.
struct BatchScratch {
    std::vector<PathState> paths;  // the camera samples' paths, then the split-off ones
    std::vector<uint32_t> active;
    std::vector<PathState> spawned;  // continuations split off in this round
    std::vector<Rng> spawnedRngs;    // and their streams (Rng::continuation)
    std::vector<Rng> splitRngs;      // the streams of the split-off paths so far
    // Per camera sample: what its path gathered before it split, and into how many
    // continuations (0: it did not reach the split; otherwise every path of the sample is one
    // of them, holding only what it gathered past the split).
    std::vector<Color> prefixL;
    std::vector<uint8_t> splitCounts;
    std::vector<float> tailSum, tailSumSq;  // its continuations' full-weight estimates (SplitTuner)
    std::vector<ExtensionQuery> extensions;
    std::vector<SurfaceHit> hits;
    FlagArray found;
    std::vector<ShadowQuery> shadows;
    std::vector<Color> shadowContribution;
    std::vector<uint32_t> shadowOwner;
    std::vector<float> visibility;

    void resize(size_t count) {
        paths.assign(count, PathState{});
        active.resize(count);
        splitRngs.clear();
        prefixL.assign(count, Color());
        splitCounts.assign(count, 0);
    }

    /// Room for a round of `count` paths: splitting makes a round larger than the batch.
    void reserveRound(size_t count) {
        if (extensions.size() >= count) return;
        extensions.resize(count);
        hits.resize(count);
        shadows.resize(count);
        shadowContribution.resize(count);
        shadowOwner.resize(count);
        visibility.resize(count);
    }
};

BatchScratch& batchScratch() {
    static thread_local BatchScratch scratch;
    return scratch;
}

/// ExtensionQuery::arrival of the vertex `hit`: a vertex that a cache placed off its surface
/// says nothing about the gap it is in.
float arrivalAt(const SurfaceHit& hit) { return hit.approximate ? kInfinity : hit.t; }

/// A vertex's material as the path tracer shades it: the side it is seen from and its BSDF,
/// built once. A material made of lobes evaluates its textures (a filtered lookup each at
/// the camera's hits) here, not in every eval, pdf and sample. The same numbers:
/// LobeMaterial builds this mix for each.
class VertexShading {
public:
    VertexShading(const Material& material, const TexCoord& uv, const SurfaceHit& hit, Vec3 wo)
        : m_material(material),
          m_uv(uv),
          m_side(shadingSide(material, hit.ng, hit.ns, wo)),
          m_wo(m_side.frame.toLocal(wo)),
          m_mix(!material.isTransmissive()),
          m_built(material.lobes(uv, m_wo, &m_mix)) {}

    const Frame& frame() const { return m_side.frame; }
    Vec3 ng() const { return m_side.ng; }  ///< on the side the path arrived from (opaque)
    bool transmissive() const { return m_material.isTransmissive(); }
    Color eval(Vec3 wiLocal) const {
        return m_built ? m_mix.eval(m_wo, wiLocal) : m_material.eval(m_uv, m_wo, wiLocal);
    }
    float pdf(Vec3 wiLocal) const {
        return m_built ? m_mix.pdf(m_wo, wiLocal) : m_material.pdf(m_uv, m_wo, wiLocal);
    }
    std::optional<BsdfSample> sample(float uLobe, Vec2 u) const {
        return m_built ? m_mix.sample(m_wo, uLobe, u) : m_material.sample(m_uv, m_wo, uLobe, u);
    }

private:
    const Material& m_material;
    TexCoord m_uv;
    ShadingSide m_side;
    Vec3 m_wo;
    LobeMix m_mix;
    bool m_built;
};

/// A light sample waiting for its visibility test: what it adds where the light is visible.
struct PendingLight {
    ShadowQuery query;
    Color contribution;
};

/// Next-event estimation at the vertex `hit` of path s: a light chosen by `lights`, a point
/// on it, weighted against BSDF sampling by the power heuristic where `useMis`. Nullopt where
/// it adds nothing whatever the visibility.
std::optional<PendingLight> sampleLight(const Scene& scene, const LightSampler& lights,
                                        const PathState& s, const SurfaceHit& hit,
                                        const VertexShading& shading, bool useMis, Rng& rng) {
    float lightPmf = 0.0f;
    const size_t lightIndex = lights.sampleIndex(rng.nextFloat(), &lightPmf);
    const Light* light = lightPmf > 0 ? scene.lights[lightIndex].get() : nullptr;
    Vec2 u = rng.next2D();
    if (!light || !(lightPmf > 0)) return std::nullopt;
    auto ls = light->sampleLi(hit.p, u);
    if (!ls || !(ls->pdf > 0) || ls->Li.isBlack()) return std::nullopt;
    Vec3 wiLocal = shading.frame().toLocal(ls->wi);
    // A direction on the other side of the geometric surface than the shading normal
    // suggests would leak light through it.
    bool consistent = shading.transmissive() || (dot(ls->wi, shading.ng()) > 0) == (wiLocal.z > 0);
    Color f = consistent ? shading.eval(wiLocal) * std::abs(wiLocal.z) : Color();
    if (f.isBlack()) return std::nullopt;
    float w = 1.0f;
    if (!ls->delta && useMis) w = powerHeuristic(1, ls->pdf * lightPmf, 1, shading.pdf(wiLocal));
    return PendingLight{{hit.p, shading.ng(), ls->wi, s.cacheBounce(), ls->distance,
                         rng.independentFloat(), uint32_t(lightIndex), arrivalAt(hit)},
                        s.beta * f * ls->Li * (w / (ls->pdf * lightPmf))};
}

/// Samples path p's next direction from the BSDF of the vertex `hit`, and plays Russian
/// roulette past rrDepth bounces: false ends the path.
bool continuePath(PathState& p, const VertexShading& shading, const SurfaceHit& hit, int rrDepth,
                  Rng& rng) {
    float uLobe = rng.nextFloat();
    Vec2 u = rng.next2D();
    auto bs = shading.sample(uLobe, u);
    if (!bs || bs->pdf <= 0 || bs->f.isBlack()) return false;
    Vec3 wi = shading.frame().toWorld(bs->wi);
    if (!shading.transmissive() && dot(wi, shading.ng()) <= 0) return false;  // shading-normal leak
    p.beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
    p.specularBounce = bs->specular;
    if (bs->specular) ++p.specularBounces;
    p.bsdfPdf = bs->pdf;
    if (bs->eta != 1.0f) p.etaScale *= sqr(bs->eta);
    p.prevP = hit.p;
    p.prevNg = shading.ng();
    p.arrival = arrivalAt(hit);
    p.dir = wi;
    ++p.depth;
    // Russian roulette on the throughput without the radiance scaling of refraction
    // (pbrt-v3), so paths inside glass are not killed for being "dim"; a split path's share
    // counts as its whole (rrScale).
    if (p.depth > rrDepth) {
        float q = std::max(0.05f, 1.0f - (p.beta * p.etaScale * p.rrScale).maxComponent());
        if (rng.nextFloat() < q) return false;
        p.beta *= 1.0f / (1.0f - q);
    }
    return !p.beta.isBlack();
}

/// Path s goes on from the vertex `hit` as `count` independent continuations, each with its
/// share of the throughput and, past the first, a stream of its own (Rng::continuation).
/// Each gathers from none (s's radiance so far is its camera sample's prefix). The first to
/// survive takes s's place (true: s goes on); the others are appended to `spawned` and their
/// streams to `spawnedRngs`. (Where the first ends at once, the next that survives takes s's place
/// and goes on with s's own stream.)
bool splitPath(PathState& s, const VertexShading& shading, const SurfaceHit& hit, int count,
               int rrDepth, Rng& rng, std::vector<PathState>& spawned,
               std::vector<Rng>& spawnedRngs) {
    const PathState parent = s;
    const float share = 1.0f / float(count);
    bool kept = false;
    for (int c = 0; c < count; ++c) {
        PathState next = parent;
        next.beta *= share;
        next.rrScale *= float(count);
        Rng own = c == 0 ? rng : rng.continuation(uint32_t(c));
        if (!continuePath(next, shading, hit, rrDepth, c == 0 ? rng : own)) continue;
        if (kept) {
            spawned.push_back(next);
            spawnedRngs.push_back(own);
        } else {
            s = next;
            kept = true;
        }
    }
    return kept;
}

/// A light sample's owner with this bit set is the camera sample (the rest of the bits) whose
/// prefix it adds to: the vertex where its path split.
constexpr uint32_t kPrefixOwner = 0x80000000u;

/// Path s splits at the vertex `hit` into `count` continuations (splitPath): what it
/// gathered so far becomes its camera sample's prefix (as does the light sample drawn here,
/// whose owner says so). True: s goes on.
bool splitAtVertex(PathState& s, const VertexShading& shading, const SurfaceHit& hit, int count,
                   int rrDepth, Rng& rng, BatchScratch& scratch) {
    scratch.prefixL[s.sample] += s.L;
    s.L = Color();
    scratch.splitCounts[s.sample] = uint8_t(count);
    return splitPath(s, shading, hit, count, rrDepth, rng, scratch.spawned, scratch.spawnedRngs);
}

/// Adds the round's light samples that their visibility lets through to their owners.
void addVisibleLight(BatchScratch& scratch, size_t shadowCount) {
    for (size_t i = 0; i < shadowCount; ++i) {
        if (!(scratch.visibility[i] > 0.0f)) continue;
        const Color c = scratch.shadowContribution[i] * scratch.visibility[i];
        const uint32_t owner = scratch.shadowOwner[i];
        if (owner & kPrefixOwner)
            scratch.prefixL[owner & ~kPrefixOwner] += c;
        else
            scratch.paths[owner].L += c;
    }
}

/// Wall time of a batch, and the part of it that its continuations took: each round's time
/// shared by the number of continuations among its paths (SplitTuner's c0 and c1).
class SplitTimer {
public:
    void beginRound() { m_roundStart = Clock::now(); }
    void endRound(size_t tails, size_t paths) {
        if (tails > 0)
            m_tail += seconds(Clock::now() - m_roundStart) * double(tails) / double(paths);
    }
    double tailSeconds() const { return m_tail; }
    double prefixSeconds() const { return seconds(Clock::now() - m_start) - m_tail; }

private:
    using Clock = std::chrono::steady_clock;
    static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
    Clock::time_point m_start = Clock::now(), m_roundStart = m_start;
    double m_tail = 0.0;
};

float channelMean(const Color& c) { return (c.r + c.g + c.b) * (1.0f / 3.0f); }

/// Each camera sample of a batch to `tuner`: its estimate `out[i]`, and how much its
/// continuations differ (the unbiased variance of their full-weight estimates N * L_c; the
/// continuations that ended at once count as zero).
void recordSplitStatistics(SplitTuner& tuner, int width, int height, BatchScratch& scratch,
                           const Vec2* raster, size_t count, const Color* out) {
    std::vector<float>& sum = scratch.tailSum;
    std::vector<float>& sumSq = scratch.tailSumSq;
    sum.assign(count, 0.0f);
    sumSq.assign(count, 0.0f);
    for (const PathState& p : scratch.paths) {
        const int n = scratch.splitCounts[p.sample];
        if (n == 0) continue;  // not split: all of it is prefix
        const float t = float(n) * channelMean(p.L);
        sum[p.sample] += t;
        sumSq[p.sample] += t * t;
    }
    for (size_t i = 0; i < count; ++i) {
        const int x = std::clamp(int(raster[i].x), 0, width - 1);
        const int y = std::clamp(int(raster[i].y), 0, height - 1);
        const int n = scratch.splitCounts[i];  // 0: no tail, whose variance is a zero
        const float variance =
            n >= 2 ? std::max(0.0f, (sumSq[i] - sum[i] * sum[i] / float(n)) / float(n - 1)) : 0.0f;
        tuner.addSample(y * width + x, channelMean(out[i]), variance);
    }
}

}  // namespace

float sampleSpacingFor(int spp) { return spp > 0 ? 1.0f / std::sqrt(float(spp)) : 0.125f; }

Color PathTracer::samplePixel(float px, float py, Rng& rng) const {
    const Ray ray = m_camera.generateRay(px, py);
    const Vec2 raster(px, py);
    Color L;
    radianceBatch(&ray, &raster, 1, &rng, &L);
    return L;
}

void PathTracer::sampleBatch(const Vec2* raster, size_t count, Rng* rngs, Color* out) const {
    // Its own array: radianceBatch resizes the rest of the scratch.
    static thread_local std::vector<Ray> rays;
    rays.resize(count);
    for (size_t i = 0; i < count; ++i) rays[i] = m_camera.generateRay(raster[i].x, raster[i].y);
    radianceBatch(rays.data(), raster, count, rngs, out);
}

void PathTracer::radianceBatch(const Ray* startRays, const Vec2* raster, size_t count, Rng* rngs,
                               Color* out) const {
    const bool useLightSampling = m_settings.direct != DirectLighting::kBsdfOnly;
    const bool useMis = m_settings.direct == DirectLighting::kMis;
    BatchScratch& scratch = batchScratch();
    scratch.resize(count);
    std::vector<PathState>& paths = scratch.paths;
    std::vector<uint32_t>& active = scratch.active;
    for (size_t i = 0; i < count; ++i) {
        paths[i].prevP = startRays[i].origin;
        paths[i].dir = startRays[i].dir;
        paths[i].raster = raster[i];
        paths[i].sample = uint32_t(i);
        paths[i].rng = uint32_t(i);
        active[i] = uint32_t(i);
    }
    std::vector<ExtensionQuery>& extensions = scratch.extensions;
    std::vector<SurfaceHit>& hits = scratch.hits;
    std::vector<ShadowQuery>& shadows = scratch.shadows;
    std::vector<Color>& shadowContribution = scratch.shadowContribution;
    std::vector<uint32_t>& shadowOwner = scratch.shadowOwner;
    std::vector<float>& visibility = scratch.visibility;

    // Weight of emission found by BSDF sampling, against light sampling of the same light.
    auto emissionWeight = [&](const PathState& s, const Light* light, float lightPdf) {
        if (s.specularBounce) return 1.0f;
        if (!useLightSampling) return 1.0f;
        if (!useMis) return 0.0f;
        return powerHeuristic(1, s.bsdfPdf, 1, lightPdf * m_lightSampler.pmf(light));
    };

    // Every path's next vertex, then every path's shading and light sample, then every light
    // sample's visibility: each step is one batch for the backend, whose lookups overlap.
    auto rngOf = [&](const PathState& s) -> Rng& {
        return s.rng < count ? rngs[s.rng] : scratch.splitRngs[s.rng - count];
    };
    SplitTimer timer;
    while (!active.empty()) {
        scratch.reserveRound(active.size());
        bool* found = scratch.found.atLeast(active.size());
        const size_t roundPaths = active.size();
        size_t tailsInRound = 0;
        if (m_collecting) timer.beginRound();
        for (size_t k = 0; k < active.size(); ++k) {
            PathState& s = paths[active[k]];
            tailsInRound += scratch.splitCounts[s.sample] > 0;  // split in an earlier round
            extensions[k] = {s.prevP,
                             s.prevNg,
                             s.dir,
                             s.cacheBounce(),
                             s.specularBounce && s.depth > 0,
                             rngOf(s).independentFloat(),
                             s.arrival};
        }
        m_backend->nextVertices(extensions.data(), active.size(), hits.data(), found);

        size_t shadowCount = 0, stillActive = 0;
        for (size_t k = 0; k < active.size(); ++k) {
            const uint32_t index = active[k];
            PathState& s = paths[index];
            Rng& rng = rngOf(s);
            const SurfaceHit& hit = hits[k];
            // Continues the path (keeps it for the next round) or ends it.
            auto keep = [&] { active[stillActive++] = index; };
            if (!found[k]) {
                for (const Light* light : m_infiniteLights) {
                    Color Le = light->Le(s.dir);
                    if (Le.isBlack()) continue;
                    float w = emissionWeight(
                        s, light, s.specularBounce ? 0.0f : light->pdfLi(s.prevP, s.dir, {}, {}));
                    s.L += s.beta * Le * w;
                }
                continue;
            }
            Vec3 wo = -s.dir;
            if (hit.lightId != kInvalidId) {
                const Light* light = m_scene.lights[hit.lightId].get();
                // Cached vertices do not know their triangle: the light's common orientation.
                Color Le = hit.primId != kInvalidId ? light->emittedAt(hit.primId, hit.ng, wo)
                                                    : light->emitted(hit.ng, wo);
                if (!Le.isBlack()) {
                    float lightPdf =
                        s.specularBounce ? 0.0f : light->pdfLi(s.prevP, s.dir, hit.p, hit.ng);
                    s.L += s.beta * Le * emissionWeight(s, light, lightPdf);
                }
            }
            if (s.depth >= m_settings.maxDepth) continue;

            const Material* material = m_scene.material(hit.materialId);
            if (!material) {
                // An interface without a surface ("none"): continue straight on, no bounce.
                if (++s.surfacePasses > 64) continue;
                s.prevP = hit.p;
                s.prevNg = faceForward(hit.ng, s.dir);
                s.arrival = arrivalAt(hit);
                keep();
                continue;
            }

            const TexCoord uv = textureLookupPoint(m_scene, m_camera, m_settings.sampleSpacing, hit,
                                                   *material, s.depth == 0 ? &s.raster : nullptr);
            const VertexShading shading(*material, uv, hit, wo);

            // Where the path splits, this vertex's light sample adds to its camera sample's
            // prefix, not to a continuation. It splits once, where its next ray would be the
            // bounce that the backend is told is splitBounce: not at a mirror, whose
            // continuations would all leave alike, and past one at its first other vertex.
            const bool smooth = material->hasSmoothLobes();
            const bool splits = splitting() && s.cacheBounce() + 1 == m_settings.splitBounce &&
                                smooth && scratch.splitCounts[s.sample] == 0;
            if (useLightSampling && smooth && m_lightSampler.size() > 0) {
                if (auto pending =
                        sampleLight(m_scene, m_lightSampler, s, hit, shading, useMis, rng)) {
                    shadows[shadowCount] = pending->query;
                    shadowContribution[shadowCount] = pending->contribution;
                    shadowOwner[shadowCount++] = splits ? kPrefixOwner | s.sample : index;
                }
            }

            if (splits ? splitAtVertex(s, shading, hit, splitCountNow(), m_settings.rrDepth, rng,
                                       scratch)
                       : continuePath(s, shading, hit, m_settings.rrDepth, rng))
                keep();
        }
        active.resize(stillActive);
        for (size_t i = 0; i < scratch.spawned.size(); ++i) {
            PathState& next = scratch.spawned[i];
            next.rng = uint32_t(count + scratch.splitRngs.size());
            scratch.splitRngs.push_back(scratch.spawnedRngs[i]);
            active.push_back(uint32_t(paths.size()));
            paths.push_back(next);
        }
        scratch.spawned.clear();
        scratch.spawnedRngs.clear();

        m_backend->lightVisibilities(shadows.data(), shadowCount, visibility.data());
        addVisibleLight(scratch, shadowCount);
        if (m_collecting) timer.endRound(tailsInRound, roundPaths);
    }
    for (size_t i = 0; i < count; ++i) out[i] = scratch.prefixL[i];
    for (const PathState& p : paths) out[p.sample] += p.L;
    if (m_collecting) {
        m_tuner->addTime(timer.prefixSeconds(), timer.tailSeconds(), count);
        recordSplitStatistics(*m_tuner, m_camera.width(), m_camera.height(), scratch, raster, count,
                              out);
    }
}

}  // namespace viscache
