#include "viscache/scene/texture_factory.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "viscache/scene/image_cache.h"
#include "viscache/scene/textures.h"
#include "viscache/util/log.h"

namespace viscache {

namespace {

/// What differs between colour and float textures: where named ones live, how constants are
/// read, and how a texture of the other kind is converted.
template <typename T>
struct TextureKind;

template <>
struct TextureKind<Color> {
    static const std::map<std::string, ColorTexturePtr>& same(const NamedTextures& n) {
        return n.colors;
    }
    static ColorTexturePtr fromOther(const NamedTextures& n, const std::string& name) {
        auto it = n.floats.find(name);
        return it == n.floats.end() ? nullptr : std::make_shared<GreyTexture>(it->second);
    }
    static Color constant(const ParamSet& p, const std::string& name, Color def) {
        // A "float" value where a colour is expected is a grey (pbrt-v3 scenes do this).
        if (p.typeOf(name) == "float") return Color(p.getFloat(name, def.r));
        return p.getRGB(name, def);
    }
    static Color grey(float v) { return Color(v); }
};

template <>
struct TextureKind<float> {
    static const std::map<std::string, FloatTexturePtr>& same(const NamedTextures& n) {
        return n.floats;
    }
    static FloatTexturePtr fromOther(const NamedTextures& n, const std::string& name) {
        auto it = n.colors.find(name);
        return it == n.colors.end() ? nullptr : std::make_shared<AverageTexture>(it->second);
    }
    static float constant(const ParamSet& p, const std::string& name, float def) {
        return p.getFloat(name, def);
    }
    static float grey(float v) { return v; }
};

template <typename T>
std::shared_ptr<const Texture<T>> getParam(const ParamSet& params, const std::string& name,
                                           T def, const NamedTextures& named) {
    if (std::optional<std::string> texName = params.getTextureName(name)) {
        const auto& same = TextureKind<T>::same(named);
        if (auto it = same.find(*texName); it != same.end()) return it->second;
        if (auto other = TextureKind<T>::fromOther(named, *texName)) return other;
        const Param* p = params.find(name);
        throw Error(p ? p->location : params.location,
                    "unknown texture '" + *texName + "' for parameter '" + name + "'");
    }
    return std::make_shared<ConstantTexture<T>>(TextureKind<T>::constant(params, name, def));
}

UvMapping readMapping(const ParamSet& params, const LoadContext& ctx) {
    std::string mapping = params.getString("mapping", "uv");
    if (mapping != "uv")
        warn("{}: texture mapping '{}' is not supported (textures are uv functions); using uv",
             ctx.location.toString(), mapping);
    return {params.getFloat("uscale", 1), params.getFloat("vscale", 1),
            params.getFloat("udelta", 0), params.getFloat("vdelta", 0)};
}

bool hasExtension(const std::string& path, const std::string& ext) {
    if (path.size() < ext.size()) return false;
    std::string tail = path.substr(path.size() - ext.size());
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) {
        return char(std::tolower(c));
    });
    return tail == ext;
}

template <typename T>
std::shared_ptr<const Texture<T>> makeImageMap(const ParamSet& params, const LoadContext& ctx) {
    std::string filename = params.getString("filename", "");
    if (filename.empty()) throw Error(ctx.location, "imagemap texture needs a \"filename\"");
    std::string path = ctx.resolve(filename);
    // pbrt-v3: 8-bit formats hold sRGB-encoded values by default.
    bool gamma = params.getBool("gamma", hasExtension(path, ".tga") || hasExtension(path, ".png"));
    float scale = params.getFloat("scale", 1);
    bool invert = params.getBool("invert", false);
    UvMapping mapping = readMapping(params, ctx);
    std::string wrapName = params.getString("wrap", "repeat");
    WrapMode wrap = WrapMode::Repeat;
    if (wrapName == "clamp") wrap = WrapMode::Clamp;
    else if (wrapName == "black") wrap = WrapMode::Black;
    else if (wrapName != "repeat")
        warn("{}: unknown wrap mode '{}'; using repeat", ctx.location.toString(), wrapName);
    MipFilter filter;
    filter.trilinear = params.getBool("trilinear", false);
    filter.maxAnisotropy = params.getFloat("maxanisotropy", 8);
    if (!(filter.maxAnisotropy >= 1) || !std::isfinite(filter.maxAnisotropy))
        throw Error(ctx.location, fmt::format("imagemap \"maxanisotropy\" must be at least 1 "
                                              "and finite, got {}",
                                              filter.maxAnisotropy));

    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        ctx.reportMissing(ctx.location, params.getString("filename", ""),
                          "the texture is a constant 0.5");
        return std::make_shared<ConstantTexture<T>>(TextureKind<T>::grey(0.5f));
    }
    return std::make_shared<ImageTexture<T>>(
        mipMapShared(loadImageShared(path, gamma, ctx.location)), mapping, wrap, filter, scale,
        invert);
}

template <typename T>
std::shared_ptr<const Texture<T>> makeTextureOfClass(const std::string& className,
                                                     const ParamSet& params,
                                                     const NamedTextures& named,
                                                     const LoadContext& ctx) {
    using Ptr = std::shared_ptr<const Texture<T>>;
    T one = TextureKind<T>::grey(1), zero = TextureKind<T>::grey(0);
    if (className == "imagemap") return makeImageMap<T>(params, ctx);
    if (className == "constant")
        return std::make_shared<ConstantTexture<T>>(TextureKind<T>::constant(params, "value", one));
    if (className == "scale") {
        Ptr a = getParam<T>(params, "tex1", one, named), b = getParam<T>(params, "tex2", one, named);
        return std::make_shared<ScaleTexture<T>>(a, b);
    }
    if (className == "mix") {
        Ptr a = getParam<T>(params, "tex1", zero, named), b = getParam<T>(params, "tex2", one, named);
        return std::make_shared<MixTexture<T>>(a, b, getParam<float>(params, "amount", 0.5f, named));
    }
    if (className == "checkerboard") {
        int dimension = params.getInt("dimension", 2);
        if (dimension != 2)
            warn("{}: only 2D checkerboards are supported (textures are uv functions)",
                 ctx.location.toString());
        params.getString("aamode", "closedform");
        Ptr a = getParam<T>(params, "tex1", one, named), b = getParam<T>(params, "tex2", zero, named);
        return std::make_shared<CheckerboardTexture<T>>(a, b, readMapping(params, ctx));
    }
    warn("{}: unsupported texture class '{}'; using constant 0.5", ctx.location.toString(),
         className);
    return std::make_shared<ConstantTexture<T>>(TextureKind<T>::grey(0.5f));
}

template <typename T>
std::shared_ptr<const Texture<T>> makeTexture(const std::string& className,
                                              const ParamSet& params, const NamedTextures& named,
                                              const LoadContext& ctx) {
    auto texture = makeTextureOfClass<T>(className, params, named, ctx);
    if (texture->lookups() > kMaxTextureLookups)
        throw Error(ctx.location, fmt::format("texture of textures nested too far: one lookup "
                                              "would visit more than {} textures",
                                              kMaxTextureLookups));
    return texture;
}

}  // namespace

ColorTexturePtr makeColorTexture(const std::string& className, const ParamSet& params,
                                 const NamedTextures& named, const LoadContext& ctx) {
    return makeTexture<Color>(className, params, named, ctx);
}

FloatTexturePtr makeFloatTexture(const std::string& className, const ParamSet& params,
                                 const NamedTextures& named, const LoadContext& ctx) {
    return makeTexture<float>(className, params, named, ctx);
}

ColorTexturePtr getColorParam(const ParamSet& params, const std::string& name, Color def,
                              const NamedTextures& named) {
    return getParam<Color>(params, name, def, named);
}

FloatTexturePtr getFloatParam(const ParamSet& params, const std::string& name, float def,
                              const NamedTextures& named) {
    return getParam<float>(params, name, def, named);
}

}  // namespace viscache
