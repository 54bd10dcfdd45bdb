#include "viscache/render/vpl.h"

#include <tbb/parallel_for.h>

#include "viscache/render/shading_side.h"
#include "viscache/util/rng.h"

namespace viscache {

namespace {

/// The VPLs of light path `index`.
void tracePath(const EmbreeScene& accel, const LightSampler& lights, const VplSettings& settings,
               uint64_t seed, int index, std::vector<Vpl>& out) {
    const Scene& scene = accel.scene();
    Rng rng(hashSeed(seed, uint64_t(index), 0x76706cull));
    float pmf = 0.0f;
    const Light* light = lights.sample(rng.nextFloat(), &pmf);
    if (!light || !(pmf > 0.0f)) return;
    Vec2 uPos = rng.next2D(), uDir = rng.next2D();
    std::optional<EmissionSample> e = light->sampleLe(uPos, uDir);
    if (!e || e->weight.isBlack()) return;
    const Color power = e->weight / (pmf * float(settings.paths));
    Color beta(1.0f);  // throughput of the path so far
    Ray ray{e->origin, e->dir};
    for (int depth = 1, passes = 0; depth <= settings.maxDepth;) {
        SurfaceHit hit;
        if (!accel.intersect(ray, &hit)) return;
        const Material* material = scene.material(hit.materialId);
        if (!material) {  // an interface without a surface: straight on
            if (++passes > 64) return;
            ray.origin = accel.offsetOrigin(hit.p, hit.ng, ray.dir);
            continue;
        }
        Vec3 wo = -ray.dir;
        const ShadingSide side = shadingSide(*material, hit.ng, hit.ns, wo);
        const Vec3 ng = side.ng;
        const Frame& frame = side.frame;
        Vec3 woLocal = frame.toLocal(wo);
        // The VPL re-emits on the side the light arrived from. Transmissive surfaces
        // (curtains) keep the mesh orientation for scattering, so orient theirs here; as on
        // the camera side, only their reflection is lit from VPLs.
        const bool back = dot(wo, hit.ng) < 0;
        Vec3 vng = back ? -hit.ng : hit.ng;
        Vec3 vns = back ? -hit.ns : hit.ns;
        if (dot(vns, vng) < 0) vns = vng;
        Frame vframe = Frame::fromNormal(vns);
        Vec3 vwo = vframe.toLocal(wo);
        if (material->hasSmoothLobes() && vwo.z > 0) {
            Vpl v;
            v.p = hit.p;
            v.ng = vng;
            v.frame = vframe;
            v.woLocal = vwo;
            v.uv = hit.uv;
            v.materialId = hit.materialId;
            v.power = power * beta;
            v.depth = depth;
            v.lambertian = material->lambertian(hit.uv, &v.albedo);
            out.push_back(v);
        }
        if (depth == settings.maxDepth) return;
        float uLobe = rng.nextFloat();
        auto bs = material->sample(hit.uv, woLocal, uLobe, rng.next2D());
        if (!bs || bs->pdf <= 0 || bs->f.isBlack()) return;
        Vec3 wi = frame.toWorld(bs->wi);
        if (!material->isTransmissive() && dot(wi, ng) <= 0) return;
        beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
        ray = Ray{accel.offsetOrigin(hit.p, hit.ng, wi), wi};
        ++depth;
        if (depth > settings.rrDepth) {
            float q = std::max(0.05f, 1.0f - beta.maxComponent());
            if (rng.nextFloat() < q) return;
            beta *= 1.0f / (1.0f - q);
        }
        if (beta.isBlack()) return;
    }
}

}  // namespace

std::vector<Vpl> traceVpls(const EmbreeScene& accel, const LightSampler& lights,
                           const VplSettings& settings, uint64_t seed) {
    // Per-path lists joined in path order, so the result does not depend on the schedule.
    std::vector<std::vector<Vpl>> perPath(size_t(std::max(0, settings.paths)));
    tbb::parallel_for(0, settings.paths, [&](int i) {
        tracePath(accel, lights, settings, seed, i, perPath[size_t(i)]);
    });
    std::vector<Vpl> vpls;
    for (auto& list : perPath) vpls.insert(vpls.end(), list.begin(), list.end());
    return vpls;
}

}  // namespace viscache
