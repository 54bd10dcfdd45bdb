#include "viscache/scene/material_factory.h"

#include <atomic>

#include <fmt/format.h>

#include "viscache/scene/materials.h"
#include "viscache/scene/mix_material.h"
#include "viscache/scene/textures.h"
#include "viscache/util/log.h"

namespace viscache {

namespace {

/// pbrt-v3's copper defaults for "metal", reduced to RGB.
constexpr Color kCopperEta(0.200438f, 0.924033f, 1.10221f);
constexpr Color kCopperK(3.91295f, 2.45285f, 2.14219f);

/// "uroughness"/"vroughness", each falling back to "roughness" and then to `def`.
Roughness readRoughness(const ParamSet& params, const NamedTextures& named, float def) {
    Roughness r;
    FloatTexturePtr iso = getFloatParam(params, "roughness", def, named);
    r.u = params.has("uroughness") ? getFloatParam(params, "uroughness", def, named) : iso;
    r.v = params.has("vroughness") ? getFloatParam(params, "vroughness", def, named) : iso;
    r.remap = params.getBool("remaproughness", true);
    return r;
}

/// "eta", else "index" (pbrt-v3 accepts both for glass and uber), else 1.5.
FloatTexturePtr readEta(const ParamSet& params, const NamedTextures& named) {
    if (params.has("eta")) return getFloatParam(params, "eta", 1.5f, named);
    return getFloatParam(params, "index", 1.5f, named);
}

std::shared_ptr<const Material> greyMatte() {
    return std::make_shared<MatteMaterial>(std::make_shared<ConstantTexture<Color>>(Color(0.5f)),
                                           std::make_shared<ConstantTexture<float>>(0.0f));
}

std::shared_ptr<const Material> makeMix(const ParamSet& params, const NamedTextures& named,
                                        const LoadContext& ctx, const NamedMaterials* materials) {
    std::string name1 = params.getString("namedmaterial1", "");
    std::string name2 = params.getString("namedmaterial2", "");
    ColorTexturePtr amount = getColorParam(params, "amount", Color(0.5f), named);
    auto lookup = [&](const std::string& name) -> std::shared_ptr<const Material> {
        if (!materials) return nullptr;
        auto it = materials->find(name);
        return it == materials->end() ? nullptr : it->second;
    };
    std::shared_ptr<const Material> m1 = lookup(name1), m2 = lookup(name2);
    if (m1 && m2) {
        auto mix = std::make_shared<MixMaterial>(m1, m2, amount);
        if (mix->nestedMaterials() > kMaxNestedMaterials)
            throw Error(ctx.location, fmt::format("mix of mix materials nested too far: one "
                                                  "evaluation would visit more than {} materials",
                                                  kMaxNestedMaterials));
        return mix;
    }
    warn("{}: mix material: named material '{}' not available; using {}",
         ctx.location.toString(), m1 ? name2 : name1,
         m1 ? "'" + name1 + "' alone" : (m2 ? "'" + name2 + "' alone" : "a grey matte"));
    if (m1) return m1;
    if (m2) return m2;
    return greyMatte();
}

}  // namespace

std::shared_ptr<const Material> makeMaterial(const std::string& type, const ParamSet& params,
                                             const NamedTextures& named, const LoadContext& ctx,
                                             const NamedMaterials* materials) {
    if (type.empty() || type == "none" || type == "interface") return nullptr;
    if (const Param* bump = params.find("bumpmap")) {
        bump->used = true;
        static std::atomic<bool> warned{false};
        if (!warned.exchange(true))
            warn("{}: bump mapping is not supported; \"bumpmap\" is ignored (warned once)",
                 bump->location.toString());
    }
    auto color = [&](const char* name, Color def) {
        return getColorParam(params, name, def, named);
    };
    auto scalar = [&](const char* name, float def) {
        return getFloatParam(params, name, def, named);
    };

    if (type == "matte") return std::make_shared<MatteMaterial>(color("Kd", Color(0.5f)),
                                                                scalar("sigma", 0));
    if (type == "plastic")
        return std::make_shared<PlasticMaterial>(color("Kd", Color(0.25f)),
                                                 color("Ks", Color(0.25f)),
                                                 readRoughness(params, named, 0.1f));
    if (type == "substrate")
        return std::make_shared<SubstrateMaterial>(color("Kd", Color(0.5f)),
                                                   color("Ks", Color(0.5f)),
                                                   readRoughness(params, named, 0.1f));
    if (type == "metal")
        return std::make_shared<MetalMaterial>(color("eta", kCopperEta), color("k", kCopperK),
                                               readRoughness(params, named, 0.01f));
    if (type == "mirror") return std::make_shared<MirrorMaterial>(color("Kr", Color(0.9f)));
    if (type == "glass") {
        // pbrt-v3's glass has only u/v roughness (default 0: smooth).
        Roughness r;
        r.u = scalar("uroughness", 0);
        r.v = scalar("vroughness", 0);
        r.remap = params.getBool("remaproughness", true);
        r.zeroIsSmooth = true;
        return std::make_shared<GlassMaterial>(color("Kr", Color(1)), color("Kt", Color(1)),
                                               readEta(params, named), r);
    }
    if (type == "uber") {
        UberParams p;
        p.kd = color("Kd", Color(0.25f));
        p.ks = color("Ks", Color(0.25f));
        p.kr = color("Kr", Color(0));
        p.kt = color("Kt", Color(0));
        p.opacity = color("opacity", Color(1));
        p.eta = readEta(params, named);
        p.roughness = readRoughness(params, named, 0.1f);
        return std::make_shared<UberMaterial>(std::move(p));
    }
    if (type == "mix") return makeMix(params, named, ctx, materials);

    warn("{}: unsupported material type '{}'; using a grey matte", ctx.location.toString(), type);
    for (const Param& p : params.params()) p.used = true;  // one warning is enough
    return greyMatte();
}

std::shared_ptr<const Material> makeDefaultMaterial() { return greyMatte(); }

}  // namespace viscache
