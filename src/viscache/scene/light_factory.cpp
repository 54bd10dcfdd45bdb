#include "viscache/scene/light_factory.h"

#include <filesystem>

#include "viscache/scene/image.h"
#include "viscache/scene/lights/area_light.h"
#include "viscache/scene/lights/distant_light.h"
#include "viscache/scene/lights/infinite_light.h"
#include "viscache/scene/lights/light_common.h"
#include "viscache/scene/lights/point_light.h"
#include "viscache/scene/lights/spot_light.h"
#include "viscache/util/frame.h"
#include "viscache/util/log.h"

namespace viscache {

namespace {

std::unique_ptr<Light> makePoint(const ParamSet& params, const Transform& lightToWorld) {
    Color I = params.getRGB("I", Color(1.0f)) * detail::lightScale(params);
    Vec3 from = params.getPoint("from", Vec3(0, 0, 0));
    return std::make_unique<PointLight>(lightToWorld.applyPoint(from), I);
}

std::unique_ptr<Light> makeSpot(const ParamSet& params, const Transform& lightToWorld) {
    Color I = params.getRGB("I", Color(1.0f)) * detail::lightScale(params);
    float coneAngle = params.getFloat("coneangle", 30.0f);
    float coneDelta = params.getFloat("conedelta", 5.0f);
    Vec3 from = params.getPoint("from", Vec3(0, 0, 0));
    Vec3 to = params.getPoint("to", Vec3(0, 0, 1));
    Vec3 axis = to - from;
    if (!(length(axis) > 0))
        throw Error(params.location, "spot light: 'from' and 'to' are the same point");
    // pbrt-v3: light space has the cone along +z at the origin, placed by
    // CTM * Translate(from) * Inverse(dirToZ).
    Frame f = Frame::fromNormal(normalize(axis));
    Matrix4 zToDir = Matrix4::identity();
    for (int r = 0; r < 3; ++r) {
        zToDir.m[r][0] = f.t[r];
        zToDir.m[r][1] = f.b[r];
        zToDir.m[r][2] = f.n[r];
    }
    Transform spotToWorld = lightToWorld * Transform::translate(from) *
                            Transform(zToDir, zToDir.transposed());
    return std::make_unique<SpotLight>(spotToWorld, I, coneAngle, coneDelta);
}

std::unique_ptr<Light> makeDistant(const ParamSet& params, const Transform& lightToWorld) {
    Color L = params.getRGB("L", Color(1.0f)) * detail::lightScale(params);
    Vec3 from = params.getPoint("from", Vec3(0, 0, 0));
    Vec3 to = params.getPoint("to", Vec3(0, 0, 1));
    Vec3 w = lightToWorld.applyVector(from - to);
    if (!(length(w) > 0))
        throw Error(params.location, "distant light: 'from' and 'to' are the same point");
    return std::make_unique<DistantLight>(w, L);
}

std::unique_ptr<Light> makeInfinite(const ParamSet& params, const Transform& lightToWorld,
                                    const LoadContext& ctx) {
    Color L = params.getRGB("L", Color(1.0f)) * detail::lightScale(params);
    (void)params.getInt("samples", 1);  // pbrt's sample count hint: the integrator decides
    std::string mapname = params.getString("mapname", "");
    if (mapname.empty()) return std::make_unique<InfiniteLight>(lightToWorld, L);
    std::string path = ctx.resolve(mapname);
    SourceLocation where = ctx.location;
    if (const Param* p = params.find("mapname")) where = p->location;
    if (!std::filesystem::exists(path)) {
        ctx.reportMissing(where, mapname, "the environment is a constant");
        return std::make_unique<InfiniteLight>(lightToWorld, L);
    }
    // Environment maps are radiance: PFM/EXR are linear and so are taken as they are.
    Image map = loadImage(path, false);
    return std::make_unique<InfiniteLight>(lightToWorld, std::move(map), L);
}

}  // namespace

std::unique_ptr<Light> makeLight(const std::string& type, const ParamSet& params,
                                 const Transform& lightToWorld, const LoadContext& ctx) {
    if (type == "point") return makePoint(params, lightToWorld);
    if (type == "spot") return makeSpot(params, lightToWorld);
    if (type == "distant") return makeDistant(params, lightToWorld);
    if (type == "infinite") return makeInfinite(params, lightToWorld, ctx);
    SourceLocation where = params.location.file.empty() ? ctx.location : params.location;
    warn("{}: unsupported light type '{}' ignored", where.toString(), type);
    return nullptr;
}

std::unique_ptr<Light> makeAreaLight(const TriangleMesh& mesh) {
    return std::make_unique<AreaLight>(mesh);
}

}  // namespace viscache
