#include "viscache/render/path_tracer.h"

#include "viscache/util/frame.h"
#include "viscache/util/sampling.h"

namespace viscache {

PathTracer::PathTracer(const EmbreeScene& accel, const PerspectiveCamera& camera,
                       const PathTracerSettings& settings, const VisibilityBackend* backend)
    : m_scene(accel.scene()), m_camera(camera), m_settings(settings),
      m_lightSampler(accel.scene().lights), m_exact(accel),
      m_backend(backend ? backend : &m_exact) {
    for (const auto& light : m_scene.lights)
        if (light->isInfinite()) m_infiniteLights.push_back(light.get());
}

Color PathTracer::samplePixel(float px, float py, Rng& rng) const {
    return radiance(m_camera.generateRay(px, py), rng);
}

Color PathTracer::radiance(const Ray& cameraRay, Rng& rng) const {
    const bool useLightSampling = m_settings.direct != DirectLighting::kBsdfOnly;
    const bool useMis = m_settings.direct == DirectLighting::kMis;
    Color L, beta(1.0f);
    Ray ray = cameraRay;
    bool specularBounce = true;  // the camera ray counts as "specular": emission taken fully
    float bsdfPdf = 0.0f;        // solid-angle pdf of the direction that produced `ray`
    Vec3 prevP = ray.origin;
    Vec3 prevNg;  // geometric normal at prevP on the side the path left (zero: the camera)
    float etaScale = 1.0f;
    int surfacePasses = 0;

    // Weight of emission found by BSDF sampling, against light sampling of the same light.
    auto emissionWeight = [&](const Light* light, float lightPdf) {
        if (specularBounce) return 1.0f;
        if (!useLightSampling) return 1.0f;
        if (!useMis) return 0.0f;
        return powerHeuristic(1, bsdfPdf, 1, lightPdf * m_lightSampler.pmf(light));
    };

    for (int depth = 0;;) {
        SurfaceHit hit;
        if (!m_backend->nextVertex(prevP, prevNg, ray.dir, depth, specularBounce && depth > 0,
                                   rng.nextFloat(), &hit)) {
            for (const Light* light : m_infiniteLights) {
                Color Le = light->Le(ray.dir);
                if (Le.isBlack()) continue;
                float w = emissionWeight(light, specularBounce ? 0.0f
                                                               : light->pdfLi(prevP, ray.dir, {}, {}));
                L += beta * Le * w;
            }
            break;
        }
        Vec3 wo = -ray.dir;
        if (hit.lightId != kInvalidId) {
            const Light* light = m_scene.lights[hit.lightId].get();
            // Cached vertices do not know their triangle: the light's common orientation.
            Color Le = hit.primId != kInvalidId ? light->emittedAt(hit.primId, hit.ng, wo)
                                                : light->emitted(hit.ng, wo);
            if (!Le.isBlack()) {
                float lightPdf = specularBounce ? 0.0f : light->pdfLi(prevP, ray.dir, hit.p, hit.ng);
                L += beta * Le * emissionWeight(light, lightPdf);
            }
        }
        if (depth >= m_settings.maxDepth) break;

        const Material* material =
            hit.materialId != kInvalidId ? m_scene.materials[hit.materialId].get() : nullptr;
        if (!material) {
            // An interface without a surface ("none"): continue straight on, no bounce.
            if (++surfacePasses > 64) break;
            prevP = hit.p;
            prevNg = faceForward(hit.ng, ray.dir);
            continue;
        }

        // Opaque surfaces are two-sided: shade the side the ray arrived from. Transmissive
        // ones keep the mesh orientation so that entering and leaving are told apart.
        Vec3 ng = hit.ng, ns = hit.ns;
        if (!material->isTransmissive() && dot(wo, ng) < 0) {
            ng = -ng;
            ns = -ns;
        }
        if (dot(ns, ng) < 0 && !material->isTransmissive()) ns = ng;
        Frame frame = Frame::fromNormal(ns);
        Vec3 woLocal = frame.toLocal(wo);

        if (useLightSampling && material->hasSmoothLobes() && m_lightSampler.size() > 0) {
            float lightPmf = 0.0f;
            const Light* light = m_lightSampler.sample(rng.nextFloat(), &lightPmf);
            Vec2 u = rng.next2D();
            if (light && lightPmf > 0) {
                if (auto ls = light->sampleLi(hit.p, u); ls && ls->pdf > 0 && !ls->Li.isBlack()) {
                    Vec3 wiLocal = frame.toLocal(ls->wi);
                    // A direction on the other side of the geometric surface than the
                    // shading normal suggests would leak light through it.
                    bool consistent = material->isTransmissive() ||
                                      (dot(ls->wi, ng) > 0) == (wiLocal.z > 0);
                    Color f = consistent ? material->eval(hit.uv, woLocal, wiLocal) *
                                               std::abs(wiLocal.z)
                                         : Color();
                    float visible = f.isBlack() ? 0.0f
                                                : m_backend->lightVisibility(hit.p, ng, depth,
                                                                             ls->wi, ls->distance);
                    if (visible > 0.0f) {
                        float w = 1.0f;
                        if (!ls->delta && useMis)
                            w = powerHeuristic(1, ls->pdf * lightPmf, 1,
                                               material->pdf(hit.uv, woLocal, wiLocal));
                        L += beta * f * ls->Li * (visible * w / (ls->pdf * lightPmf));
                    }
                }
            }
        }

        float uLobe = rng.nextFloat();
        Vec2 u = rng.next2D();
        auto bs = material->sample(hit.uv, woLocal, uLobe, u);
        if (!bs || bs->pdf <= 0 || bs->f.isBlack()) break;
        Vec3 wi = frame.toWorld(bs->wi);
        if (!material->isTransmissive() && dot(wi, ng) <= 0) break;  // shading-normal leak
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        specularBounce = bs->specular;
        bsdfPdf = bs->pdf;
        if (bs->eta != 1.0f) etaScale *= sqr(bs->eta);
        prevP = hit.p;
        prevNg = ng;
        ray.dir = wi;
        ++depth;

        // Russian roulette on the throughput without the radiance scaling of refraction
        // (pbrt-v3), so paths inside glass are not killed for being "dim".
        if (depth > m_settings.rrDepth) {
            float q = std::max(0.05f, 1.0f - (beta * etaScale).maxComponent());
            if (rng.nextFloat() < q) break;
            beta *= 1.0f / (1.0f - q);
        }
        if (beta.isBlack()) break;
    }
    return L;
}

}  // namespace viscache
