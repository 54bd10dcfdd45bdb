#pragma once
// pbrt-v3 parser: reads directives and hands each to a ParserTarget (pbrt-v4's design), so
// the grammar and the scene construction can be tested apart.

#include <string>

#include "viscache/scene/params.h"
#include "viscache/util/error.h"

namespace viscache {

/// Where a directive was written and the directory its relative file names resolve against
/// (the directory of the file holding it, which differs per Include).
struct DirectiveSite {
    SourceLocation location;
    std::string directory;
};

/// Receives the directives of a pbrt file in order, one virtual per directive. Arguments are
/// already checked for count and kind; the target checks their meaning. Transform values
/// are in file order (pbrt's column-major layout).
class ParserTarget {
public:
    virtual ~ParserTarget() = default;

    virtual void identity(const DirectiveSite& site) = 0;
    virtual void translate(double dx, double dy, double dz, const DirectiveSite& site) = 0;
    virtual void scale(double sx, double sy, double sz, const DirectiveSite& site) = 0;
    virtual void rotate(double degrees, double ax, double ay, double az,
                        const DirectiveSite& site) = 0;
    /// LookAt eye target up, as nine numbers.
    virtual void lookAt(const double v[9], const DirectiveSite& site) = 0;
    virtual void concatTransform(const double m[16], const DirectiveSite& site) = 0;
    virtual void transform(const double m[16], const DirectiveSite& site) = 0;
    virtual void coordinateSystem(const std::string& name, const DirectiveSite& site) = 0;
    virtual void coordSysTransform(const std::string& name, const DirectiveSite& site) = 0;
    /// ActiveTransform StartTime|EndTime|All (motion blur).
    virtual void activeTransform(const std::string& which, const DirectiveSite& site) = 0;
    virtual void transformTimes(double start, double end, const DirectiveSite& site) = 0;
    virtual void reverseOrientation(const DirectiveSite& site) = 0;

    virtual void camera(const std::string& type, const ParamSet& params,
                        const DirectiveSite& site) = 0;
    virtual void film(const std::string& type, const ParamSet& params,
                      const DirectiveSite& site) = 0;
    virtual void sampler(const std::string& type, const ParamSet& params,
                         const DirectiveSite& site) = 0;
    virtual void pixelFilter(const std::string& type, const ParamSet& params,
                             const DirectiveSite& site) = 0;
    virtual void integrator(const std::string& type, const ParamSet& params,
                            const DirectiveSite& site) = 0;
    virtual void accelerator(const std::string& type, const ParamSet& params,
                             const DirectiveSite& site) = 0;
    virtual void makeNamedMedium(const std::string& name, const ParamSet& params,
                                 const DirectiveSite& site) = 0;
    /// MediumInterface "inside" ["outside"] (one name means both sides).
    virtual void mediumInterface(const std::string& inside, const std::string& outside,
                                 const DirectiveSite& site) = 0;

    virtual void worldBegin(const DirectiveSite& site) = 0;
    virtual void worldEnd(const DirectiveSite& site) = 0;
    virtual void attributeBegin(const DirectiveSite& site) = 0;
    virtual void attributeEnd(const DirectiveSite& site) = 0;
    virtual void transformBegin(const DirectiveSite& site) = 0;
    virtual void transformEnd(const DirectiveSite& site) = 0;

    /// Texture "name" "type" "class" params.
    virtual void texture(const std::string& name, const std::string& type,
                         const std::string& className, const ParamSet& params,
                         const DirectiveSite& site) = 0;
    virtual void material(const std::string& type, const ParamSet& params,
                          const DirectiveSite& site) = 0;
    virtual void makeNamedMaterial(const std::string& name, const ParamSet& params,
                                   const DirectiveSite& site) = 0;
    virtual void namedMaterial(const std::string& name, const DirectiveSite& site) = 0;
    virtual void lightSource(const std::string& type, const ParamSet& params,
                             const DirectiveSite& site) = 0;
    virtual void areaLightSource(const std::string& type, const ParamSet& params,
                                 const DirectiveSite& site) = 0;
    virtual void shape(const std::string& type, const ParamSet& params,
                       const DirectiveSite& site) = 0;
    virtual void objectBegin(const std::string& name, const DirectiveSite& site) = 0;
    virtual void objectEnd(const DirectiveSite& site) = 0;
    virtual void objectInstance(const std::string& name, const DirectiveSite& site) = 0;

    /// Called once after the last token of the top-level input (`site` points there).
    virtual void endOfInput(const DirectiveSite& site) = 0;
};

/// Includes nested deeper than this are an error (a runaway chain, not a real scene).
inline constexpr int kMaxIncludeDepth = 32;

/// Parses the pbrt file at `path`. Throws MissingFileError if it is absent and Error with
/// file:line:column on malformed input; unknown directives are warned about and skipped.
void parseFile(const std::string& path, ParserTarget& target);

/// Parses pbrt text held in memory; `name` is its file name in messages and `directory`
/// resolves relative Include and file parameters ("" = the current directory).
void parseString(const std::string& text, const std::string& name, const std::string& directory,
                 ParserTarget& target);

}  // namespace viscache
