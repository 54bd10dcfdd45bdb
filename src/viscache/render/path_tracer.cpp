#include "viscache/render/path_tracer.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include "viscache/render/shading_side.h"
#include "viscache/render/uv_footprint.h"
#include "viscache/render/vertex_shading.h"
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

/// A light sample drawn at a vertex, waiting for the BSDF's value towards it (one batch for
/// the round, ShadingValues) and then for its visibility test.
struct LightDraft {
    LightSample sample;
    float lightPmf = 0.0f;
    uint32_t lightIndex = 0;
    Vec3 wiLocal;
    Color f;  // the BSDF's value and density at wiLocal, once ShadingValues ran
    float pdf = 0.0f;
};

/// What a round knows of one of its vertices between the phases of its shading.
struct VertexWork {
    enum class Next : uint8_t {
        kEnds,             // the path ends here
        kGoesOn,           // the path goes on from here (kept for the next round)
        kShaded,           // a vertex with a BSDF, its light drawn: its continuation is next
        kAwaitsDirection,  // its BSDF sample waits for its direction (SampledDirections)
        kAwaitsValue,      // and then for the mix's value there (ShadingValues)
    };
    Next next = Next::kEnds;
    bool splits = false;      // the path splits here (splitAtVertex)
    bool lightDrawn = false;  // `light` holds a light sample
    LightDraft light;
    BsdfSample bsdf;     // kAwaitsValue: the direction drawn, f and pdf to come
    bool drawn = false;  // kAwaitsDirection: whether the lobe gave a direction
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
    // Per path of a round: its vertex's shading and what its phases pass on (PathTracer::Round).
    std::unique_ptr<std::optional<VertexShading>[]> shadings;
    std::vector<VertexWork> work;
    ShadingValues values;
    SampledDirections directions;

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
        shadings = std::make_unique<std::optional<VertexShading>[]>(count);
        work.resize(count);
    }
};

BatchScratch& batchScratch() {
    static thread_local BatchScratch scratch;
    return scratch;
}

/// ExtensionQuery::arrival of the vertex `hit`: a vertex that a cache placed off its surface
/// says nothing about the gap it is in.
float arrivalAt(const SurfaceHit& hit) { return hit.approximate ? kInfinity : hit.t; }

/// Next-event estimation at the vertex `hit`, the first half: a light chosen by `lights` and
/// a point on it. False where it adds nothing whatever the BSDF and the visibility; a
/// direction on the other side of the geometric surface than the shading normal suggests
/// would leak light through it.
bool drawLight(const Scene& scene, const LightSampler& lights, const SurfaceHit& hit,
               const VertexShading& shading, Rng& rng, LightDraft* draft) {
    const size_t lightIndex = lights.sampleIndex(rng.nextFloat(), &draft->lightPmf);
    const Light* light = draft->lightPmf > 0 ? scene.lights[lightIndex].get() : nullptr;
    Vec2 u = rng.next2D();
    if (!light || !(draft->lightPmf > 0)) return false;
    auto ls = light->sampleLi(hit.p, u);
    if (!ls || !(ls->pdf > 0) || ls->Li.isBlack()) return false;
    draft->sample = *ls;
    draft->lightIndex = uint32_t(lightIndex);
    draft->wiLocal = shading.frame().toLocal(ls->wi);
    return shading.transmissive() || (dot(ls->wi, shading.ng()) > 0) == (draft->wiLocal.z > 0);
}

/// A light sample waiting for its visibility test: what it adds where the light is visible.
struct PendingLight {
    ShadowQuery query;
    Color contribution;
};

/// The second half, with the BSDF's value and density in `draft`: weighted against BSDF
/// sampling by the power heuristic where `useMis`. Nullopt where it adds nothing.
std::optional<PendingLight> finishLight(const PathState& s, const SurfaceHit& hit,
                                        const VertexShading& shading, const LightDraft& draft,
                                        bool useMis, Rng& rng) {
    const LightSample& ls = draft.sample;
    Color f = draft.f * std::abs(draft.wiLocal.z);
    if (f.isBlack()) return std::nullopt;
    float w = 1.0f;
    if (!ls.delta && useMis) w = powerHeuristic(1, ls.pdf * draft.lightPmf, 1, draft.pdf);
    return PendingLight{{hit.p, shading.ng(), ls.wi, s.cacheBounce(), ls.distance,
                         rng.independentFloat(), draft.lightIndex, arrivalAt(hit)},
                        s.beta * f * ls.Li * (w / (ls.pdf * draft.lightPmf))};
}

/// Path p goes on along the BSDF sample `bs` of the vertex `hit`, and plays Russian roulette
/// past rrDepth bounces: false ends the path.
bool continueWith(PathState& p, const VertexShading& shading, const SurfaceHit& hit,
                  const std::optional<BsdfSample>& bs, int rrDepth, Rng& rng) {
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

/// Samples path p's next direction from the BSDF of the vertex `hit` and goes on
/// (continueWith): false ends the path.
bool continuePath(PathState& p, const VertexShading& shading, const SurfaceHit& hit, int rrDepth,
                  Rng& rng) {
    float uLobe = rng.nextFloat();
    Vec2 u = rng.next2D();
    return continueWith(p, shading, hit, shading.sample(uLobe, u), rrDepth, rng);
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

/// One round of a batch: every path's next vertex from the backend, then every vertex's
/// shading in phases (the BSDF values of each phase asked of the whole round at once, in
/// lanes by kind of material: ShadingValues), then every light sample's visibility. Each
/// path draws its random numbers in the order that one path at a time would.
class PathTracer::Round {
public:
    Round(const PathTracer& tracer, BatchScratch& scratch, size_t count, Rng* rngs)
        : m_tracer(tracer),
          m_scratch(scratch),
          m_count(count),
          m_rngs(rngs),
          m_lightSampling(tracer.m_settings.direct != DirectLighting::kBsdfOnly),
          m_mis(tracer.m_settings.direct == DirectLighting::kMis) {}

    /// Runs the round over the active paths; the split-off continuations join them.
    void run(bool collecting, SplitTimer& timer);

private:
    Rng& rngOf(const PathState& s) const {
        return s.rng < m_count ? m_rngs[s.rng] : m_scratch.splitRngs[s.rng - m_count];
    }
    /// Weight of emission found by BSDF sampling, against light sampling of the same light.
    float emissionWeight(const PathState& s, const Light* light, float lightPdf) const {
        if (s.specularBounce || !m_lightSampling) return 1.0f;
        if (!m_mis) return 0.0f;
        return powerHeuristic(1, s.bsdfPdf, 1, lightPdf * m_tracer.m_lightSampler.pmf(light));
    }
    /// Asks the backend for every active path's next vertex.
    void findVertices(bool* found);
    /// Path k's vertex: the emission it sees, whether it ends, its shading, its light sample.
    void meetVertex(size_t k, bool found);
    /// What path s sees of the lights at its vertex `hit` (an escape where not found).
    void addEmission(PathState& s, const SurfaceHit& hit, bool found) const;
    /// Vertex k's light sample finished and its next direction drawn.
    void drawContinuation(size_t k);
    /// Vertex k's BSDF sample with its direction drawn: its value asked for, or the path ends.
    void takeDirection(size_t k);
    /// Vertex k's BSDF sample finished with the mix's value at its direction.
    void finishContinuation(size_t k);
    void addLightSample(const PendingLight& light, uint32_t owner);

    const PathTracer& m_tracer;
    BatchScratch& m_scratch;
    size_t m_count;
    Rng* m_rngs;
    bool m_lightSampling, m_mis;
    size_t m_shadowCount = 0;
};

void PathTracer::Round::findVertices(bool* found) {
    const std::vector<uint32_t>& active = m_scratch.active;
    for (size_t k = 0; k < active.size(); ++k) {
        const PathState& s = m_scratch.paths[active[k]];
        m_scratch.extensions[k] = {s.prevP,
                                   s.prevNg,
                                   s.dir,
                                   s.cacheBounce(),
                                   s.specularBounce && s.depth > 0,
                                   rngOf(s).independentFloat(),
                                   s.arrival};
    }
    m_tracer.m_backend->nextVertices(m_scratch.extensions.data(), active.size(),
                                     m_scratch.hits.data(), found);
}

void PathTracer::Round::addEmission(PathState& s, const SurfaceHit& hit, bool found) const {
    if (!found) {
        for (const Light* light : m_tracer.m_infiniteLights) {
            Color Le = light->Le(s.dir);
            if (Le.isBlack()) continue;
            float w = emissionWeight(
                s, light, s.specularBounce ? 0.0f : light->pdfLi(s.prevP, s.dir, {}, {}));
            s.L += s.beta * Le * w;
        }
        return;
    }
    if (hit.lightId == kInvalidId) return;
    const Light* light = m_tracer.m_scene.lights[hit.lightId].get();
    // Cached vertices do not know their triangle: the light's common orientation.
    const Vec3 wo = -s.dir;
    Color Le = hit.primId != kInvalidId ? light->emittedAt(hit.primId, hit.ng, wo)
                                        : light->emitted(hit.ng, wo);
    if (Le.isBlack()) return;
    float lightPdf = s.specularBounce ? 0.0f : light->pdfLi(s.prevP, s.dir, hit.p, hit.ng);
    s.L += s.beta * Le * emissionWeight(s, light, lightPdf);
}

void PathTracer::Round::meetVertex(size_t k, bool found) {
    const Scene& scene = m_tracer.m_scene;
    const PathTracerSettings& settings = m_tracer.m_settings;
    VertexWork& work = m_scratch.work[k];
    work.next = VertexWork::Next::kEnds;
    PathState& s = m_scratch.paths[m_scratch.active[k]];
    const SurfaceHit& hit = m_scratch.hits[k];
    addEmission(s, hit, found);
    if (!found || s.depth >= settings.maxDepth) return;
    const Vec3 wo = -s.dir;

    const Material* material = scene.material(hit.materialId);
    if (!material) {
        // An interface without a surface ("none"): continue straight on, no bounce.
        if (++s.surfacePasses > 64) return;
        s.prevP = hit.p;
        s.prevNg = faceForward(hit.ng, s.dir);
        s.arrival = arrivalAt(hit);
        work.next = VertexWork::Next::kGoesOn;
        return;
    }

    const TexCoord uv = textureLookupPoint(scene, m_tracer.m_camera, settings.sampleSpacing, hit,
                                           *material, s.depth == 0 ? &s.raster : nullptr);
    const VertexShading& shading = m_scratch.shadings[k].emplace(*material, uv, hit.ng, hit.ns, wo);
    work.next = VertexWork::Next::kShaded;

    // Where the path splits, this vertex's light sample adds to its camera sample's prefix,
    // not to a continuation. It splits once, where its next ray would be the bounce that the
    // backend is told is splitBounce: not at a mirror, whose continuations would all leave
    // alike, and past one at its first other vertex.
    const bool smooth = material->hasSmoothLobes();
    work.splits = m_tracer.splitting() && s.cacheBounce() + 1 == settings.splitBounce && smooth &&
                  m_scratch.splitCounts[s.sample] == 0;
    work.lightDrawn =
        m_lightSampling && smooth && m_tracer.m_lightSampler.size() > 0 &&
        drawLight(scene, m_tracer.m_lightSampler, hit, shading, rngOf(s), &work.light);
    // The density weighs the light sample against BSDF sampling only (finishLight).
    if (work.lightDrawn)
        m_scratch.values.add(shading, work.light.wiLocal, &work.light.f,
                             !work.light.sample.delta && m_mis ? &work.light.pdf : nullptr);
}

void PathTracer::Round::addLightSample(const PendingLight& light, uint32_t owner) {
    m_scratch.shadows[m_shadowCount] = light.query;
    m_scratch.shadowContribution[m_shadowCount] = light.contribution;
    m_scratch.shadowOwner[m_shadowCount++] = owner;
}

void PathTracer::Round::drawContinuation(size_t k) {
    VertexWork& work = m_scratch.work[k];
    const uint32_t index = m_scratch.active[k];
    PathState& s = m_scratch.paths[index];
    Rng& rng = rngOf(s);
    const SurfaceHit& hit = m_scratch.hits[k];
    const VertexShading& shading = *m_scratch.shadings[k];
    const int rrDepth = m_tracer.m_settings.rrDepth;
    if (work.lightDrawn)
        if (auto pending = finishLight(s, hit, shading, work.light, m_mis, rng))
            addLightSample(*pending, work.splits ? kPrefixOwner | s.sample : index);
    work.next = VertexWork::Next::kEnds;
    if (work.splits) {
        if (splitAtVertex(s, shading, hit, m_tracer.splitCountNow(), rrDepth, rng, m_scratch))
            work.next = VertexWork::Next::kGoesOn;
        return;
    }
    float uLobe = rng.nextFloat();
    Vec2 u = rng.next2D();
    float alphaX = 0.0f, alphaY = 0.0f;
    const LaneDirection kind = shading.laneDirection(uLobe, &alphaX, &alphaY);
    if (kind != LaneDirection::kNone) {
        work.next = VertexWork::Next::kAwaitsDirection;
        m_scratch.directions.add(kind, shading.woLocal(), u, alphaX, alphaY, &work.bsdf.wi,
                                 &work.drawn);
        return;
    }
    bool needsValue = false;
    std::optional<BsdfSample> bs = shading.sampleDirection(uLobe, u, &needsValue);
    if (bs && needsValue) {
        work.bsdf = *bs;
        work.next = VertexWork::Next::kAwaitsValue;
        m_scratch.values.add(shading, bs->wi, &work.bsdf.f, &work.bsdf.pdf);
        return;
    }
    if (continueWith(s, shading, hit, bs, rrDepth, rng)) work.next = VertexWork::Next::kGoesOn;
}

void PathTracer::Round::takeDirection(size_t k) {
    VertexWork& work = m_scratch.work[k];
    if (!work.drawn) {
        work.next = VertexWork::Next::kEnds;
        return;
    }
    work.bsdf.specular = false;
    work.bsdf.eta = 1.0f;
    work.next = VertexWork::Next::kAwaitsValue;
    m_scratch.values.add(*m_scratch.shadings[k], work.bsdf.wi, &work.bsdf.f, &work.bsdf.pdf);
}

void PathTracer::Round::finishContinuation(size_t k) {
    VertexWork& work = m_scratch.work[k];
    PathState& s = m_scratch.paths[m_scratch.active[k]];
    const std::optional<BsdfSample> bs =
        LobeMix::finishSample(work.bsdf, work.bsdf.f, work.bsdf.pdf);
    work.next = continueWith(s, *m_scratch.shadings[k], m_scratch.hits[k], bs,
                             m_tracer.m_settings.rrDepth, rngOf(s))
                    ? VertexWork::Next::kGoesOn
                    : VertexWork::Next::kEnds;
}

void PathTracer::Round::run(bool collecting, SplitTimer& timer) {
    std::vector<uint32_t>& active = m_scratch.active;
    std::vector<PathState>& paths = m_scratch.paths;
    m_scratch.reserveRound(active.size());
    m_scratch.values.clear();
    m_scratch.directions.clear();
    bool* found = m_scratch.found.atLeast(active.size());
    const size_t roundPaths = active.size();
    size_t tailsInRound = 0;
    if (collecting) timer.beginRound();
    for (uint32_t index : active) tailsInRound += m_scratch.splitCounts[paths[index].sample] > 0;
    findVertices(found);

    for (size_t k = 0; k < active.size(); ++k) meetVertex(k, found[k]);
    m_scratch.values.run();
    for (size_t k = 0; k < active.size(); ++k)
        if (m_scratch.work[k].next == VertexWork::Next::kShaded) drawContinuation(k);
    m_scratch.directions.run();
    for (size_t k = 0; k < active.size(); ++k)
        if (m_scratch.work[k].next == VertexWork::Next::kAwaitsDirection) takeDirection(k);
    m_scratch.values.run();
    size_t stillActive = 0;
    for (size_t k = 0; k < active.size(); ++k) {
        if (m_scratch.work[k].next == VertexWork::Next::kAwaitsValue) finishContinuation(k);
        if (m_scratch.work[k].next == VertexWork::Next::kGoesOn) active[stillActive++] = active[k];
    }
    active.resize(stillActive);
    for (size_t i = 0; i < m_scratch.spawned.size(); ++i) {
        PathState& next = m_scratch.spawned[i];
        next.rng = uint32_t(m_count + m_scratch.splitRngs.size());
        m_scratch.splitRngs.push_back(m_scratch.spawnedRngs[i]);
        active.push_back(uint32_t(paths.size()));
        paths.push_back(next);
    }
    m_scratch.spawned.clear();
    m_scratch.spawnedRngs.clear();

    m_tracer.m_backend->lightVisibilities(m_scratch.shadows.data(), m_shadowCount,
                                          m_scratch.visibility.data());
    addVisibleLight(m_scratch, m_shadowCount);
    if (collecting) timer.endRound(tailsInRound, roundPaths);
}

void PathTracer::radianceBatch(const Ray* startRays, const Vec2* raster, size_t count, Rng* rngs,
                               Color* out) const {
    BatchScratch& scratch = batchScratch();
    scratch.resize(count);
    for (size_t i = 0; i < count; ++i) {
        PathState& p = scratch.paths[i];
        p.prevP = startRays[i].origin;
        p.dir = startRays[i].dir;
        p.raster = raster[i];
        p.sample = uint32_t(i);
        p.rng = uint32_t(i);
        scratch.active[i] = uint32_t(i);
    }
    SplitTimer timer;
    while (!scratch.active.empty()) Round(*this, scratch, count, rngs).run(m_collecting, timer);
    for (size_t i = 0; i < count; ++i) out[i] = scratch.prefixL[i];
    for (const PathState& p : scratch.paths) out[p.sample] += p.L;
    if (m_collecting) {
        m_tuner->addTime(timer.prefixSeconds(), timer.tailSeconds(), count);
        recordSplitStatistics(*m_tuner, m_camera.width(), m_camera.height(), scratch, raster, count,
                              out);
    }
}

}  // namespace viscache
