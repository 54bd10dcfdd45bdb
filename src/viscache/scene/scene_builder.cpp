#include "viscache/scene/scene_builder.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>

#include "viscache/scene/light_factory.h"
#include "viscache/scene/material_factory.h"
#include "viscache/scene/ply.h"
#include "viscache/scene/shapes.h"
#include "viscache/util/log.h"

namespace viscache {

namespace {

/// Marks every parameter read: for directives whose parameters we deliberately ignore
/// (PixelFilter, film file names, sampler settings) so they do not produce noise.
void markAllUsed(const ParamSet& params) {
    for (const Param& p : params.params()) p.used = true;
}

Transform fromFileMatrix(const double m[16], const char* directive, const DirectiveSite& site) {
    Matrix4 matrix = Matrix4::fromColumnMajor(m);
    bool ok = false;
    Matrix4 inv = matrix.inverted(&ok);
    if (!ok) throw Error(site.location, fmt::format("{} matrix is singular", directive));
    return Transform(matrix, inv);
}

}  // namespace

SceneBuilder::SceneBuilder(const LoadOptions& options) : m_options(options) {}

LoadContext SceneBuilder::context(const DirectiveSite& site) const {
    return LoadContext{site.directory, m_options.ignoreMissing, site.location, m_missing};
}

void SceneBuilder::requireWorld(const char* directive, const DirectiveSite& site) const {
    if (!m_inWorld)
        throw Error(site.location, fmt::format("{} is only allowed between WorldBegin and WorldEnd",
                                               directive));
}

void SceneBuilder::requireOptions(const char* directive, const DirectiveSite& site) const {
    if (m_inWorld)
        throw Error(site.location, fmt::format("{} must come before WorldBegin", directive));
}

// ---- transforms -------------------------------------------------------------------------

void SceneBuilder::applyTransform(const Transform& t, bool replace) {
    // Motion blur is not rendered: the start transform is the one that counts.
    if (m_endTimeOnly) return;
    m_state.ctm = replace ? t : m_state.ctm * t;
}

void SceneBuilder::identity(const DirectiveSite&) { applyTransform(Transform(), true); }

void SceneBuilder::translate(double dx, double dy, double dz, const DirectiveSite&) {
    applyTransform(Transform::translate(Vec3(float(dx), float(dy), float(dz))), false);
}

void SceneBuilder::scale(double sx, double sy, double sz, const DirectiveSite&) {
    applyTransform(Transform::scale(Vec3(float(sx), float(sy), float(sz))), false);
}

void SceneBuilder::rotate(double degrees, double ax, double ay, double az, const DirectiveSite& site) {
    if (ax == 0 && ay == 0 && az == 0) throw Error(site.location, "Rotate axis is zero");
    applyTransform(Transform::rotate(degrees, Vec3(float(ax), float(ay), float(az))), false);
}

void SceneBuilder::lookAt(const double v[9], const DirectiveSite& site) {
    Vec3 eye{float(v[0]), float(v[1]), float(v[2])};
    Vec3 target{float(v[3]), float(v[4]), float(v[5])};
    Vec3 up{float(v[6]), float(v[7]), float(v[8])};
    Vec3 dir = target - eye;
    if (lengthSquared(dir) == 0) throw Error(site.location, "LookAt eye and target are the same point");
    if (lengthSquared(up) == 0 || lengthSquared(cross(normalize(up), normalize(dir))) < 1e-12f)
        throw Error(site.location, "LookAt up vector is zero or parallel to the viewing direction");
    applyTransform(Transform::lookAt(eye, target, up), false);
}

void SceneBuilder::concatTransform(const double m[16], const DirectiveSite& site) {
    applyTransform(fromFileMatrix(m, "ConcatTransform", site), false);
}

void SceneBuilder::transform(const double m[16], const DirectiveSite& site) {
    applyTransform(fromFileMatrix(m, "Transform", site), true);
}

void SceneBuilder::coordinateSystem(const std::string& name, const DirectiveSite&) {
    m_coordinateSystems[name] = m_state.ctm;
}

void SceneBuilder::coordSysTransform(const std::string& name, const DirectiveSite& site) {
    auto it = m_coordinateSystems.find(name);
    if (it == m_coordinateSystems.end()) {
        warn("{}: unknown coordinate system '{}' ignored", site.location.toString(), name);
        return;
    }
    applyTransform(it->second, true);
}

void SceneBuilder::activeTransform(const std::string& which, const DirectiveSite& site) {
    if (which != "All" && !m_warnedMotion) {
        warn("{}: motion blur is not supported; the start transform is used",
             site.location.toString());
        m_warnedMotion = true;
    }
    m_endTimeOnly = which == "EndTime";
}

void SceneBuilder::transformTimes(double, double, const DirectiveSite&) {}

void SceneBuilder::reverseOrientation(const DirectiveSite&) {
    m_state.reverseOrientation = !m_state.reverseOrientation;
}

// ---- rendering options ------------------------------------------------------------------

void SceneBuilder::camera(const std::string& type, const ParamSet& params, const DirectiveSite& site) {
    requireOptions("Camera", site);
    if (type != "perspective")
        warn("{}: camera '{}' is not supported; using a perspective camera",
             site.location.toString(), type);
    // pbrt: the CTM at Camera maps world to camera space; "camera" names its inverse.
    Transform cameraToWorld = m_state.ctm.inverse();
    m_coordinateSystems["camera"] = cameraToWorld;
    m_scene.camera.cameraToWorld = cameraToWorld;
    float fov = params.getFloat("fov", 90.0f);
    if (params.has("halffov")) fov = 2.0f * params.getFloat("halffov", 45.0f);
    if (!(fov > 0.0f && fov < 180.0f)) {
        const Param* p = params.find(params.has("fov") ? "fov" : "halffov");
        throw Error(p ? p->location : site.location,
                    fmt::format("camera field of view must be in (0, 180) degrees, got {}", fov));
    }
    m_scene.camera.fovDegrees = fov;
    if (params.getFloat("lensradius", 0.0f) > 0.0f)
        warn("{}: depth of field (lensradius) is not supported; using a pinhole camera",
             site.location.toString());
    // Settings that do not change a pinhole image, or that the CLI owns.
    for (const char* name : {"focaldistance", "frameaspectratio", "screenwindow", "shutteropen",
                             "shutterclose"})
        if (const Param* p = params.find(name)) p->used = true;
    params.warnUnused(fmt::format("Camera \"{}\"", type));
}

void SceneBuilder::film(const std::string& type, const ParamSet& params, const DirectiveSite& site) {
    requireOptions("Film", site);
    if (type != "image" && type != "rgb" && type != "gbuffer" && type != "spectral")
        warn("{}: film '{}' is not supported; its resolution is used", site.location.toString(), type);
    // pbrt's defaults apply once a Film is given.
    int w = params.getInt("xresolution", 1280);
    int h = params.getInt("yresolution", 720);
    if (w <= 0 || h <= 0)
        throw Error(site.location, fmt::format("film resolution must be positive, got {}x{}", w, h));
    m_scene.width = w;
    m_scene.height = h;
    m_scene.filmLocation = site.location;
    markAllUsed(params);  // file name, crop window, ...: the CLI decides the output
}

void SceneBuilder::sampler(const std::string& type, const ParamSet& params,
                           const DirectiveSite& site) {
    requireOptions("Sampler", site);
    const auto kind = parseSamplerType(type);
    if (!kind)
        throw Error(site.location,
                    fmt::format("unknown sampler \"{}\" (known: {})", type,
                                fmt::join(samplerNames(), ", ")));
    SamplerDesc& d = m_scene.sampler;
    d.type = *kind;
    d.name = type;
    int spp = params.getInt("pixelsamples", m_scene.pixelSamples);
    if (d.type == SamplerType::kStratified) {
        // pbrt-v3's stratified sampler takes x by y strata, and that many samples.
        auto strata = [&](const char* axis) {
            const int n = params.getInt(axis, 4);
            if (n < 1 || n > 4096)
                throw Error(params.find(axis)->location,
                            fmt::format("{} must be between 1 and 4096, got {}", axis, n));
            return n;
        };
        d.xSamples = strata("xsamples");
        d.ySamples = strata("ysamples");
        d.jitter = params.getBool("jitter", true);
        spp = d.xSamples * d.ySamples;
    }
    if (spp <= 0)
        throw Error(params.find("pixelsamples")->location,
                    fmt::format("pixelsamples must be positive, got {}", spp));
    m_scene.pixelSamples = spp;
    markAllUsed(params);
}

void SceneBuilder::pixelFilter(const std::string& type, const ParamSet& params,
                               const DirectiveSite& site) {
    requireOptions("PixelFilter", site);
    const auto filterType = parseFilterType(type);
    if (!filterType)
        throw Error(site.location,
                    fmt::format("unknown PixelFilter \"{}\" (box, triangle, gaussian, mitchell, "
                                "sinc)",
                                type));
    PixelFilterDesc d = defaultFilter(*filterType);
    d.radius = Vec2(params.getFloat("xwidth", d.radius.x), params.getFloat("ywidth", d.radius.y));
    d.alpha = params.getFloat("alpha", d.alpha);
    d.b = params.getFloat("B", d.b);
    d.c = params.getFloat("C", d.c);
    d.tau = params.getFloat("tau", d.tau);
    try {
        checkFilter(d);  // its parameters' errors, at the directive
    } catch (const Error& e) {
        throw Error(site.location, e.what());
    }
    m_scene.filter = d;
    markAllUsed(params);
}

void SceneBuilder::integrator(const std::string&, const ParamSet& params, const DirectiveSite& site) {
    requireOptions("Integrator", site);
    int depth = params.getInt("maxdepth", m_scene.maxDepth);
    if (depth < 0)
        throw Error(params.find("maxdepth")->location,
                    fmt::format("maxdepth must not be negative, got {}", depth));
    m_scene.maxDepth = depth;
    markAllUsed(params);  // the integrator itself is chosen on the command line
}

void SceneBuilder::accelerator(const std::string&, const ParamSet& params, const DirectiveSite&) {
    markAllUsed(params);  // Embree builds its own BVH
}

void SceneBuilder::makeNamedMedium(const std::string&, const ParamSet& params,
                                   const DirectiveSite& site) {
    markAllUsed(params);
    if (!m_warnedMedia) {
        warn("{}: participating media are not supported; ignored", site.location.toString());
        m_warnedMedia = true;
    }
}

void SceneBuilder::mediumInterface(const std::string&, const std::string&, const DirectiveSite&) {}

// ---- blocks -----------------------------------------------------------------------------

void SceneBuilder::worldBegin(const DirectiveSite& site) {
    if (m_inWorld) throw Error(site.location, "WorldBegin inside the world block");
    m_inWorld = true;
    m_sawWorld = true;
    m_state.ctm = Transform();
    m_endTimeOnly = false;
    m_coordinateSystems["world"] = Transform();
}

// pbrt-v3 warned about blocks left open; pbrt-v4 refuses the scene, and so do we: an
// unbalanced file usually lost a line, and what follows it has the wrong transform.
void SceneBuilder::refuseUnclosed(const DirectiveSite& site) const {
    if (m_currentObject)
        throw Error(site.location,
                    fmt::format("ObjectBegin \"{}\" without ObjectEnd", *m_currentObject));
    if (m_stack.empty()) return;
    const Saved& s = m_stack.back();
    std::string more = m_stack.size() > 1
                           ? fmt::format(" ({} blocks are open at {})", m_stack.size(),
                                         site.location.toString())
                           : std::string();
    throw Error(s.begin, fmt::format("{} without a matching {}{}",
                                     s.attribute ? "AttributeBegin" : "TransformBegin",
                                     s.attribute ? "AttributeEnd" : "TransformEnd", more));
}

void SceneBuilder::worldEnd(const DirectiveSite& site) {
    requireWorld("WorldEnd", site);
    refuseUnclosed(site);
    m_inWorld = false;
}

void SceneBuilder::endOfInput(const DirectiveSite& site) {
    refuseUnclosed(site);
    if (!m_sawWorld) throw Error(site.location, "end of file before WorldBegin");
    m_missing->throwIfAny();
}

void SceneBuilder::pushBlock(bool attribute, const DirectiveSite& site) {
    // A bound on input depth: the stack is a vector, but each entry copies the state.
    if (m_stack.size() >= size_t(kMaxBlockDepth))
        throw Error(site.location, fmt::format("{} nested deeper than {} blocks",
                                               attribute ? "AttributeBegin" : "TransformBegin",
                                               kMaxBlockDepth));
    m_stack.push_back({attribute, attribute ? m_state : GraphicsState{}, m_state.ctm,
                       m_endTimeOnly, site.location});
}

void SceneBuilder::attributeBegin(const DirectiveSite& site) { pushBlock(true, site); }
void SceneBuilder::transformBegin(const DirectiveSite& site) { pushBlock(false, site); }

void SceneBuilder::popBlock(bool attribute, const DirectiveSite& site) {
    const char* end = attribute ? "AttributeEnd" : "TransformEnd";
    const char* begin = attribute ? "AttributeBegin" : "TransformBegin";
    if (m_stack.empty())
        throw Error(site.location, fmt::format("{} without a matching {}", end, begin));
    Saved& top = m_stack.back();
    if (top.attribute != attribute)
        throw Error(site.location,
                    fmt::format("{} does not match the {} at {}", end,
                                top.attribute ? "AttributeBegin" : "TransformBegin",
                                top.begin.toString()));
    if (attribute) m_state = std::move(top.state);
    m_state.ctm = top.ctm;
    m_endTimeOnly = top.endTimeOnly;
    m_stack.pop_back();
}

void SceneBuilder::attributeEnd(const DirectiveSite& site) { popBlock(true, site); }
void SceneBuilder::transformEnd(const DirectiveSite& site) { popBlock(false, site); }

// ---- appearance -------------------------------------------------------------------------

void SceneBuilder::texture(const std::string& name, const std::string& type,
                           const std::string& className, const ParamSet& params,
                           const DirectiveSite& site) {
    requireWorld("Texture", site);
    LoadContext ctx = context(site);
    if (type == "spectrum" || type == "color" || type == "rgb") {
        m_state.textures.colors[name] = makeColorTexture(className, params, m_state.textures, ctx);
    } else if (type == "float") {
        m_state.textures.floats[name] = makeFloatTexture(className, params, m_state.textures, ctx);
    } else {
        throw Error(site.location, fmt::format("unknown texture type '{}' for texture '{}' "
                                               "(expected \"spectrum\" or \"float\")", type, name));
    }
    params.warnUnused(fmt::format("Texture \"{}\" \"{}\"", name, className));
}

uint32_t SceneBuilder::addMaterial(std::shared_ptr<const Material> m) {
    m_scene.materials.push_back(std::move(m));
    return uint32_t(m_scene.materials.size() - 1);
}

uint32_t SceneBuilder::currentMaterial() {
    if (m_state.materialId != kInvalidId) return m_state.materialId;
    // One shared default entry, created only if some shape needs it.
    if (m_defaultMaterial == kInvalidId) m_defaultMaterial = addMaterial(makeDefaultMaterial());
    return m_defaultMaterial;
}

std::shared_ptr<const Material> SceneBuilder::buildMaterial(const std::string& type,
                                                           const ParamSet& params,
                                                           const DirectiveSite& site) const {
    // Only "mix" refers to other materials by name; build the lookup just for it.
    NamedMaterials named;
    if (type == "mix")
        for (const auto& [name, id] : m_state.namedMaterials) named[name] = m_scene.materials[id];
    return makeMaterial(type, params, m_state.textures, context(site), &named);
}

void SceneBuilder::material(const std::string& type, const ParamSet& params, const DirectiveSite& site) {
    requireWorld("Material", site);
    m_state.materialId = addMaterial(buildMaterial(type, params, site));
    params.warnUnused(fmt::format("Material \"{}\"", type));
}

void SceneBuilder::makeNamedMaterial(const std::string& name, const ParamSet& params,
                                     const DirectiveSite& site) {
    requireWorld("MakeNamedMaterial", site);
    if (!params.has("type"))
        throw Error(site.location,
                    fmt::format("MakeNamedMaterial \"{}\" needs a \"string type\" parameter", name));
    std::string type = params.getString("type", "");
    if (m_state.namedMaterials.count(name))
        warn("{}: named material '{}' redefined", site.location.toString(), name);
    m_state.namedMaterials[name] = addMaterial(buildMaterial(type, params, site));
    params.warnUnused(fmt::format("MakeNamedMaterial \"{}\"", name));
}

void SceneBuilder::namedMaterial(const std::string& name, const DirectiveSite& site) {
    requireWorld("NamedMaterial", site);
    auto it = m_state.namedMaterials.find(name);
    if (it == m_state.namedMaterials.end())
        throw Error(site.location, fmt::format("unknown named material '{}'", name));
    m_state.materialId = it->second;
}

// ---- lights -----------------------------------------------------------------------------

void SceneBuilder::lightSource(const std::string& type, const ParamSet& params,
                               const DirectiveSite& site) {
    requireWorld("LightSource", site);
    std::unique_ptr<Light> light = makeLight(type, params, m_state.ctm, context(site));
    if (light) m_scene.lights.push_back(std::move(light));
    params.warnUnused(fmt::format("LightSource \"{}\"", type));
}

void SceneBuilder::areaLightSource(const std::string& type, const ParamSet& params,
                                   const DirectiveSite& site) {
    requireWorld("AreaLightSource", site);
    if (type != "diffuse") {
        warn("{}: area light '{}' is not supported; ignored", site.location.toString(), type);
        markAllUsed(params);
        m_state.emissive = false;
        return;
    }
    Color L = params.getRGB("L", Color(1.0f));
    // pbrt-v3 scales with an rgb/spectrum "scale", pbrt-v4 with a float one.
    if (params.typeOf("scale") == "float") L *= params.getFloat("scale", 1.0f);
    else L *= params.getRGB("scale", Color(1.0f));
    if (!L.isFinite() || L.r < 0 || L.g < 0 || L.b < 0)
        throw Error(site.location, "area light radiance L must be finite and non-negative");
    m_state.emissive = true;
    m_state.emission = L;
    m_state.twoSidedEmission = params.getBool("twosided", false);
    for (const char* name : {"samples", "nsamples"})  // sampling hints: our NEE decides
        if (const Param* p = params.find(name)) p->used = true;
    params.warnUnused("AreaLightSource \"diffuse\"");
}

// ---- shapes -----------------------------------------------------------------------------

void SceneBuilder::shape(const std::string& type, const ParamSet& params, const DirectiveSite& site) {
    requireWorld("Shape", site);
    TriangleMesh mesh;
    if (type == "trianglemesh") {
        mesh = makeTriangleMesh(params);
        mesh.name = fmt::format("{}:{}", site.location.file, site.location.line);
    } else if (type == "plymesh") {
        if (!params.has("filename"))
            throw Error(site.location, "plymesh needs a \"string filename\" parameter");
        std::string written = params.getString("filename", "");
        std::string path = context(site).resolve(written);
        if (!std::filesystem::exists(path)) {
            context(site).reportMissing(site.location, written, "the shape is skipped");
            markAllUsed(params);
            return;
        }
        try {
            mesh = fromPly(readPly(path));
        } catch (const MissingFileError&) {
            throw;
        } catch (const Error& e) {
            throw Error(site.location, e.what());  // say which directive referenced it
        }
        mesh.name = written;
    } else if (type == "sphere") {
        float radius = params.getFloat("radius", 1.0f);
        if (!(radius > 0))
            throw Error(site.location, fmt::format("sphere radius must be positive, got {}", radius));
        float zmin = params.getFloat("zmin", -radius), zmax = params.getFloat("zmax", radius);
        float phimax = params.getFloat("phimax", 360.0f);
        if (zmin > -radius || zmax < radius || phimax < 360.0f)
            warn("{}: partial spheres (zmin, zmax, phimax) are not supported; a full sphere is used",
                 site.location.toString());
        mesh = tessellateSphere(radius);
        mesh.name = fmt::format("{}:{}", site.location.file, site.location.line);
    } else {
        warn("{}: shape '{}' is not supported; skipped", site.location.toString(), type);
        markAllUsed(params);
        return;
    }
    params.warnUnused(fmt::format("Shape \"{}\"", type));
    if (mesh.indices.empty()) {
        warn("{}: shape '{}' has no triangles; skipped", site.location.toString(), mesh.name);
        return;
    }
    addMesh(std::move(mesh), site);
}

void SceneBuilder::addMesh(TriangleMesh mesh, const DirectiveSite& site) {
    transformMesh(mesh, m_state.ctm);
    mesh.flipNormals = m_state.reverseOrientation != m_state.ctm.swapsHandedness();
    mesh.materialId = currentMaterial();
    if (m_currentObject) {
        if (m_state.emissive && !m_warnedInstancedLight) {
            warn("{}: area lights inside ObjectBegin are not supported; the shape does not emit",
                 site.location.toString());
            m_warnedInstancedLight = true;
        }
        m_objects[*m_currentObject].push_back(std::move(mesh));
        return;
    }
    if (m_state.emissive) {
        mesh.emission = m_state.emission;
        mesh.twoSidedEmission = m_state.twoSidedEmission;
        if (std::unique_ptr<Light> light = makeAreaLight(mesh)) {
            mesh.lightId = uint32_t(m_scene.lights.size());
            m_scene.lights.push_back(std::move(light));
        }
    }
    m_scene.meshes.push_back(std::move(mesh));
}

// ---- instancing -------------------------------------------------------------------------

void SceneBuilder::objectBegin(const std::string& name, const DirectiveSite& site) {
    requireWorld("ObjectBegin", site);
    if (m_currentObject)
        throw Error(site.location, fmt::format("ObjectBegin \"{}\" inside ObjectBegin \"{}\"", name,
                                               *m_currentObject));
    attributeBegin(site);  // pbrt-v3: an object definition is an attribute block
    m_currentObject = name;
    m_objects[name].clear();
}

void SceneBuilder::objectEnd(const DirectiveSite& site) {
    if (!m_currentObject) throw Error(site.location, "ObjectEnd without a matching ObjectBegin");
    m_currentObject.reset();
    attributeEnd(site);
}

void SceneBuilder::objectInstance(const std::string& name, const DirectiveSite& site) {
    requireWorld("ObjectInstance", site);
    if (m_currentObject)
        throw Error(site.location, "ObjectInstance is not allowed inside ObjectBegin");
    auto it = m_objects.find(name);
    if (it == m_objects.end())
        throw Error(site.location, fmt::format("unknown object '{}'", name));
    // Instances are flattened: Embree gets plain triangles (instancing would save memory
    // but our scenes do not use it).
    for (const TriangleMesh& shape : it->second) {
        TriangleMesh copy = shape;
        transformMesh(copy, m_state.ctm);
        copy.flipNormals = shape.flipNormals != m_state.ctm.swapsHandedness();
        m_scene.meshes.push_back(std::move(copy));
    }
}

Scene SceneBuilder::finish() {
    if (m_finished) throw Error("SceneBuilder::finish called twice");
    m_finished = true;
    m_scene.finalize();
    return std::move(m_scene);
}

}  // namespace viscache
