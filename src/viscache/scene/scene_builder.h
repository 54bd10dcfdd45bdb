#pragma once
// Builds a Scene from parsed pbrt-v3 directives: the graphics state (transforms, materials,
// area lights, attribute stacks) lives here; geometry and appearance are delegated to the
// shape, material, texture and light factories.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viscache/scene/parser.h"
#include "viscache/scene/scene.h"
#include "viscache/scene/scene_loader.h"
#include "viscache/scene/texture_factory.h"

namespace viscache {

/// AttributeBegin/TransformBegin blocks open at once beyond this are an error: real scenes
/// nest a dozen deep, and each open block holds a copy of the graphics state.
inline constexpr int kMaxBlockDepth = 4096;

/// ParserTarget that accumulates a Scene. Usage: parse into it, then call finish() once.
class SceneBuilder final : public ParserTarget {
public:
    /// `options.ignoreMissing`: missing meshes and textures become warnings.
    explicit SceneBuilder(const LoadOptions& options = {});

    /// The finished scene (Scene::finalize has run). Call once, after parsing.
    Scene finish();

    void identity(const DirectiveSite& site) override;
    void translate(double dx, double dy, double dz, const DirectiveSite& site) override;
    void scale(double sx, double sy, double sz, const DirectiveSite& site) override;
    void rotate(double degrees, double ax, double ay, double az, const DirectiveSite& site) override;
    void lookAt(const double v[9], const DirectiveSite& site) override;
    void concatTransform(const double m[16], const DirectiveSite& site) override;
    void transform(const double m[16], const DirectiveSite& site) override;
    void coordinateSystem(const std::string& name, const DirectiveSite& site) override;
    void coordSysTransform(const std::string& name, const DirectiveSite& site) override;
    void activeTransform(const std::string& which, const DirectiveSite& site) override;
    void transformTimes(double start, double end, const DirectiveSite& site) override;
    void reverseOrientation(const DirectiveSite& site) override;

    void camera(const std::string& type, const ParamSet& params, const DirectiveSite& site) override;
    void film(const std::string& type, const ParamSet& params, const DirectiveSite& site) override;
    void sampler(const std::string& type, const ParamSet& params, const DirectiveSite& site) override;
    void pixelFilter(const std::string& type, const ParamSet& params,
                     const DirectiveSite& site) override;
    void integrator(const std::string& type, const ParamSet& params,
                    const DirectiveSite& site) override;
    void accelerator(const std::string& type, const ParamSet& params,
                     const DirectiveSite& site) override;
    void makeNamedMedium(const std::string& name, const ParamSet& params,
                         const DirectiveSite& site) override;
    void mediumInterface(const std::string& inside, const std::string& outside,
                         const DirectiveSite& site) override;

    void worldBegin(const DirectiveSite& site) override;
    void worldEnd(const DirectiveSite& site) override;
    void attributeBegin(const DirectiveSite& site) override;
    void attributeEnd(const DirectiveSite& site) override;
    void transformBegin(const DirectiveSite& site) override;
    void transformEnd(const DirectiveSite& site) override;

    void texture(const std::string& name, const std::string& type, const std::string& className,
                 const ParamSet& params, const DirectiveSite& site) override;
    void material(const std::string& type, const ParamSet& params, const DirectiveSite& site) override;
    void makeNamedMaterial(const std::string& name, const ParamSet& params,
                           const DirectiveSite& site) override;
    void namedMaterial(const std::string& name, const DirectiveSite& site) override;
    void lightSource(const std::string& type, const ParamSet& params,
                     const DirectiveSite& site) override;
    void areaLightSource(const std::string& type, const ParamSet& params,
                         const DirectiveSite& site) override;
    void shape(const std::string& type, const ParamSet& params, const DirectiveSite& site) override;
    void objectBegin(const std::string& name, const DirectiveSite& site) override;
    void objectEnd(const DirectiveSite& site) override;
    void objectInstance(const std::string& name, const DirectiveSite& site) override;

    void endOfInput(const DirectiveSite& site) override;

private:
    /// What AttributeBegin saves (pbrt-v3 scopes textures and named materials too).
    struct GraphicsState {
        Transform ctm;
        bool reverseOrientation = false;
        uint32_t materialId = kInvalidId;  ///< kInvalidId: pbrt's default material
        bool emissive = false;             ///< inside an AreaLightSource "diffuse" block
        Color emission;
        bool twoSidedEmission = false;
        NamedTextures textures;
        std::map<std::string, uint32_t> namedMaterials;
    };
    /// One open AttributeBegin (full state) or TransformBegin (transform only).
    struct Saved {
        bool attribute = false;
        GraphicsState state;   ///< attribute blocks only
        Transform ctm;
        bool endTimeOnly = false;
        SourceLocation begin;
    };

    LoadContext context(const DirectiveSite& site) const;
    void requireWorld(const char* directive, const DirectiveSite& site) const;
    void requireOptions(const char* directive, const DirectiveSite& site) const;
    /// Applies a transform directive: `replace` for Transform, else post-multiplies the CTM.
    void applyTransform(const Transform& t, bool replace);
    /// A material of `type` from a Material or MakeNamedMaterial directive.
    std::shared_ptr<const Material> buildMaterial(const std::string& type, const ParamSet& params,
                                                  const DirectiveSite& site) const;
    uint32_t addMaterial(std::shared_ptr<const Material> m);
    uint32_t currentMaterial();
    void pushBlock(bool attribute, const DirectiveSite& site);
    void popBlock(bool attribute, const DirectiveSite& site);
    /// Throws for a block or object definition still open at WorldEnd or the end of input.
    void refuseUnclosed(const DirectiveSite& site) const;
    void addMesh(TriangleMesh mesh, const DirectiveSite& site);

    LoadOptions m_options;
    /// Absent files, reported together when the input ends (unless ignoreMissing).
    std::shared_ptr<MissingFiles> m_missing = std::make_shared<MissingFiles>();
    Scene m_scene;
    GraphicsState m_state;
    std::vector<Saved> m_stack;
    std::map<std::string, Transform> m_coordinateSystems;
    bool m_inWorld = false;
    bool m_sawWorld = false;  ///< a WorldBegin was read (pbrt-v4: none is an error)
    bool m_endTimeOnly = false;  ///< ActiveTransform EndTime: transform directives are ignored
    uint32_t m_defaultMaterial = kInvalidId;
    std::optional<std::string> m_currentObject;  ///< inside ObjectBegin NAME
    std::map<std::string, std::vector<TriangleMesh>> m_objects;
    bool m_warnedMotion = false;
    bool m_warnedMedia = false;
    bool m_warnedInstancedLight = false;
    bool m_finished = false;
};

}  // namespace viscache
