// Instant radiosity's camera vertices and direct light (InstantRadiosity::primaryPass): what
// `path` gathers at a camera path's first diffuse or glossy vertex. A pass traces them a
// block of pixels at a time, each step's rays as one Embree stream (the camera rays of a
// block are coherent; the shadow and BSDF rays' hits are completed together), so that the
// misses of a block's rays and hits overlap instead of waiting one pixel at a time. A pixel
// draws its random numbers in the same order as samplePixel's one-pixel path.
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <vector>

#include "viscache/render/film.h"
#include "viscache/render/instant_radiosity.h"
#include "viscache/render/uv_footprint.h"
#include "viscache/util/flag_array.h"
#include "viscache/util/rng.h"
#include "viscache/util/sampling.h"

namespace viscache {

namespace {

/// Specular (or pass-through) vertices followed from the camera before giving up.
constexpr int kMaxSpecularChain = 8;

/// Pixels of a block (kBlock x kBlock) traced together.
constexpr int kBlock = 16;

}  // namespace

/// A pixel's direct-light samples, drawn before their rays are traced.
struct InstantRadiosity::DirectSample {
    Ray shadow;   ///< towards the light sample (when testShadow)
    Color light;  ///< the light sample's contribution if the shadow ray is free
    Ray bsdf;     ///< along the BSDF sample (when traceBsdf)
    Color beta;   ///< the BSDF sample's weight
    float bsdfPdf = 0.0f;
    bool testShadow = false;
    bool traceBsdf = false;
    bool firstSpecular = false;
};

/// Each thread's arrays for one block, reused from block to block.
struct InstantRadiosity::PrimaryScratch {
    std::vector<Rng> rngs;
    std::vector<Ray> rays, shadows, bsdfRays;
    std::vector<SurfaceHit> hits, bsdfHits;
    std::vector<DirectSample> samples;
    std::vector<size_t> pixel;
    std::vector<int> lit, shadowOf, bsdfOf;
    FlagArray foundFlags, blockedFlags, bsdfFoundFlags;
    bool *found = nullptr, *blocked = nullptr, *bsdfFound = nullptr;

    void reserve(size_t n) {
        rngs.resize(n);
        for (auto* v : {&rays, &shadows, &bsdfRays}) v->resize(n);
        for (auto* v : {&hits, &bsdfHits}) v->resize(n);
        samples.resize(n);
        pixel.resize(n);
        for (auto* v : {&lit, &shadowOf, &bsdfOf}) v->resize(n);
        found = foundFlags.atLeast(n);
        blocked = blockedFlags.atLeast(n);
        bsdfFound = bsdfFoundFlags.atLeast(n);
    }
};

bool InstantRadiosity::primaryVertex(float px, float py, Rng& rng, ShadingPoint* sp) const {
    const Ray ray = m_camera.generateRay(px, py);
    SurfaceHit hit;
    const bool found = m_accel.intersect(ray, &hit);
    return followCameraRay(ray, found, hit, Vec2(px, py), rng, sp);
}

bool InstantRadiosity::followCameraRay(Ray ray, bool found, SurfaceHit hit, Vec2 raster, Rng& rng,
                                       ShadingPoint* sp) const {
    Color beta(1.0f);
    sp->base = Color();
    sp->material = nullptr;
    for (int chain = 0; chain <= kMaxSpecularChain; ++chain) {
        if (chain > 0) found = m_accel.intersect(ray, &hit);
        if (!found) {
            for (const Light* light : m_infiniteLights) sp->base += beta * light->Le(ray.dir);
            return false;
        }
        Vec3 wo = -ray.dir;
        if (hit.lightId != kInvalidId)
            sp->base += beta * m_scene.lights[hit.lightId]->emittedAt(hit.primId, hit.ng, wo);
        const Material* material = m_scene.material(hit.materialId);
        if (!material) {
            ray.origin = m_accel.offsetOrigin(hit.p, hit.ng, ray.dir);
            continue;
        }
        // Shade the side the camera sees (transmissive surfaces too: ir lights their
        // reflecting side only).
        Vec3 ng = hit.ng, ns = hit.ns;
        if (dot(wo, ng) < 0) {
            ng = -ng;
            ns = -ns;
        }
        if (dot(ns, ng) < 0) ns = ng;
        Frame frame = Frame::fromNormal(ns);
        Vec3 woLocal = frame.toLocal(wo);
        // The camera's own hit has its differentials; after a mirror, the approximation
        // from the camera, as path's later hits.
        const TexCoord uv = textureLookupPoint(m_scene, m_camera, m_settings.sampleSpacing, hit,
                                               *material, chain == 0 ? &raster : nullptr);
        if (material->hasSmoothLobes() && woLocal.z > 0) {
            sp->p = hit.p;
            sp->ng = ng;
            sp->ns = ns;
            sp->frame = frame;
            sp->woLocal = woLocal;
            sp->uv = uv;
            sp->material = material;
            sp->beta = beta;
            Color albedo;
            sp->lambertian = material->lambertian(uv, &albedo);
            sp->diffuse = sp->lambertian ? beta * albedo * kInvPi : Color();
            return true;
        }
        // Mirrors and smooth glass: follow the sampled delta lobe.
        auto bs = material->sample(uv, woLocal, rng.nextFloat(), rng.next2D());
        if (!bs || bs->pdf <= 0 || bs->f.isBlack()) return false;
        Vec3 wi = frame.toWorld(bs->wi);
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        ray = Ray{m_accel.offsetOrigin(hit.p, hit.ng, wi), wi};
    }
    return false;
}

InstantRadiosity::DirectSample InstantRadiosity::sampleDirect(const ShadingPoint& sp,
                                                              Rng& rng) const {
    // As `path` gathers it at its first vertex: light sampling and BSDF sampling with MIS;
    // the BSDF-sampled ray follows delta vertices (curtains, glass) to the light.
    DirectSample d;
    const Material& m = *sp.material;
    float lightPmf = 0.0f;
    const Light* light =
        m_lightSampler.size() ? m_lightSampler.sample(rng.nextFloat(), &lightPmf) : nullptr;
    Vec2 u = rng.next2D();
    if (light && lightPmf > 0) {
        if (auto ls = light->sampleLi(sp.p, u); ls && ls->pdf > 0 && !ls->Li.isBlack()) {
            Vec3 wiLocal = sp.frame.toLocal(ls->wi);
            if (dot(ls->wi, sp.ng) > 0 && wiLocal.z > 0) {
                Color f = m.eval(sp.uv, sp.woLocal, wiLocal) * wiLocal.z;
                if (!f.isBlack()) {
                    float w = ls->delta ? 1.0f
                                        : powerHeuristic(1, ls->pdf * lightPmf, 1,
                                                         m.pdf(sp.uv, sp.woLocal, wiLocal));
                    d.light = f * ls->Li * (w / (ls->pdf * lightPmf));
                    d.shadow = m_accel.shadowRay(sp.p, sp.ng, ls->wi, ls->distance);
                    d.testShadow = true;
                }
            }
        }
    }
    float uLobe = rng.nextFloat();
    auto bs = m.sample(sp.uv, sp.woLocal, uLobe, rng.next2D());
    if (!bs || bs->pdf <= 0 || bs->f.isBlack()) return d;
    Vec3 wi = sp.frame.toWorld(bs->wi);
    if (!m.isTransmissive() && dot(wi, sp.ng) <= 0) return d;
    d.beta = bs->f * (std::abs(bs->wi.z) / bs->pdf);
    d.firstSpecular = bs->specular;
    d.bsdfPdf = bs->pdf;
    d.bsdf = Ray{m_accel.offsetOrigin(sp.p, sp.ng, wi), wi};
    d.traceBsdf = true;
    return d;
}

Color InstantRadiosity::finishDirect(const ShadingPoint& sp, const DirectSample& d, bool blocked,
                                     bool found, SurfaceHit hit, Rng& rng) const {
    Color L;
    if (d.testShadow && !blocked) L += d.light;
    if (!d.traceBsdf) return L * sp.beta;
    Color beta = d.beta;
    Vec3 prevP = sp.p;
    Ray ray = d.bsdf;
    for (int chain = 0; chain <= kMaxSpecularChain; ++chain) {
        // Emission found after a delta vertex has no light-sampling counterpart: weight 1.
        const bool mis = chain == 0 && !d.firstSpecular;
        if (chain > 0) found = m_accel.intersect(ray, &hit);
        if (!found) {
            for (const Light* inf : m_infiniteLights) {
                Color Le = inf->Le(ray.dir);
                if (Le.isBlack()) continue;
                float w = mis ? powerHeuristic(
                                    1, d.bsdfPdf, 1,
                                    inf->pdfLi(prevP, ray.dir, {}, {}) * m_lightSampler.pmf(inf))
                              : 1.0f;
                L += beta * Le * w;
            }
            break;
        }
        if (hit.lightId != kInvalidId) {
            const Light* hitLight = m_scene.lights[hit.lightId].get();
            Color Le = hitLight->emittedAt(hit.primId, hit.ng, -ray.dir);
            if (!Le.isBlack()) {
                float w = mis ? powerHeuristic(1, d.bsdfPdf, 1,
                                               hitLight->pdfLi(prevP, ray.dir, hit.p, hit.ng) *
                                                   m_lightSampler.pmf(hitLight))
                              : 1.0f;
                L += beta * Le * w;
            }
        }
        if (chain == 0 && !d.firstSpecular) break;  // a diffuse vertex: no longer direct light
        const Material* hm = m_scene.material(hit.materialId);
        if (!hm) {
            ray.origin = m_accel.offsetOrigin(hit.p, hit.ng, ray.dir);
            continue;
        }
        // Keep following only through delta lobes (pass-through curtains, glass, mirrors).
        Vec3 hng = hit.ng, hns = hit.ns;
        if (!hm->isTransmissive() && dot(-ray.dir, hng) < 0) {
            hng = -hng;
            hns = -hns;
        }
        if (dot(hns, hng) < 0 && !hm->isTransmissive()) hns = hng;
        Frame hf = Frame::fromNormal(hns);
        auto hs = hm->sample(hit.uv, hf.toLocal(-ray.dir), rng.nextFloat(), rng.next2D());
        if (!hs || !hs->specular || hs->pdf <= 0 || hs->f.isBlack()) break;
        Vec3 next = hf.toWorld(hs->wi);
        beta *= hs->f * (std::abs(hs->wi.z) / hs->pdf);
        prevP = hit.p;
        ray = Ray{m_accel.offsetOrigin(hit.p, hit.ng, next), next};
    }
    return L * sp.beta;
}

Color InstantRadiosity::directLight(const ShadingPoint& sp, Rng& rng) const {
    const DirectSample d = sampleDirect(sp, rng);
    const bool blocked = d.testShadow && m_accel.occluded(d.shadow);
    SurfaceHit hit;
    const bool found = d.traceBsdf && m_accel.intersect(d.bsdf, &hit);
    return finishDirect(sp, d, blocked, found, hit, rng);
}

void InstantRadiosity::primaryBlock(int x0, int x1, int y0, int y1, const Film& film, int pass,
                                    uint64_t seed, PrimaryScratch& s) {
    const int width = film.width();
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x, ++n) {
            // Jittered per frame, as the per-pixel driver seeds it.
            s.pixel[size_t(n)] = size_t(y) * width + x;
            s.rngs[size_t(n)] =
                pixelStream(m_settings.sampler, seed, s.pixel[size_t(n)], uint32_t(pass));
            const Film::SamplePoint point = film.samplePoint(x, y, s.rngs[size_t(n)].next2D());
            m_samplePoints[s.pixel[size_t(n)]] = point;
            s.rays[size_t(n)] = m_camera.generateRay(point.raster.x, point.raster.y);
        }
    m_accel.intersectStream(s.rays.data(), size_t(n), s.hits.data(), s.found, true);
    int lit = 0, shadows = 0, bsdfs = 0;
    for (int i = 0; i < n; ++i) {
        ShadingPoint& sp = m_points[s.pixel[size_t(i)]];
        if (!followCameraRay(s.rays[size_t(i)], s.found[size_t(i)], s.hits[size_t(i)],
                             m_samplePoints[s.pixel[size_t(i)]].raster, s.rngs[size_t(i)], &sp))
            continue;
        DirectSample& d = s.samples[size_t(lit)];
        d = sampleDirect(sp, s.rngs[size_t(i)]);
        s.lit[size_t(lit++)] = i;
        if (d.testShadow) s.shadows[size_t(shadows++)] = d.shadow;
        if (d.traceBsdf) s.bsdfRays[size_t(bsdfs++)] = d.bsdf;
    }
    m_accel.occludedStream(s.shadows.data(), size_t(shadows), s.blocked, false);
    m_accel.intersectStream(s.bsdfRays.data(), size_t(bsdfs), s.bsdfHits.data(), s.bsdfFound,
                            false);
    shadows = bsdfs = 0;
    for (int k = 0; k < lit; ++k) {
        const int i = s.lit[size_t(k)];
        const DirectSample& d = s.samples[size_t(k)];
        const bool blocked = d.testShadow && s.blocked[size_t(shadows++)];
        const bool found = d.traceBsdf && s.bsdfFound[size_t(bsdfs)];
        const SurfaceHit& hit = s.bsdfHits[size_t(d.traceBsdf ? bsdfs++ : 0)];
        ShadingPoint& sp = m_points[s.pixel[size_t(i)]];
        sp.base += finishDirect(sp, d, blocked, found, hit, s.rngs[size_t(i)]);
    }
}

void InstantRadiosity::primaryPass(int pass, uint64_t seed, const Film& film) {
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, film.height(), kBlock, 0, film.width(), kBlock),
        [&](const tbb::blocked_range2d<int>& r) {
            static thread_local PrimaryScratch scratch;
            scratch.reserve(size_t(r.rows().size()) * r.cols().size());
            primaryBlock(r.cols().begin(), r.cols().end(), r.rows().begin(), r.rows().end(), film,
                         pass, seed, scratch);
        },
        tbb::simple_partitioner());
}

}  // namespace viscache
