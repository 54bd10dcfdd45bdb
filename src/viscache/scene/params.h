#pragma once
// Typed parameter lists of pbrt directives ("float fov" [ 45 ], "texture Kd" "wood", ...).

#include <optional>
#include <string>
#include <vector>

#include "viscache/util/error.h"
#include "viscache/util/math.h"

namespace viscache {

/// One parameter as written in the file: declared type, name and its values.
struct Param {
    std::string type;  ///< "float", "integer", "point", "rgb", "string", "texture", ...
    std::string name;
    std::vector<double> numbers;       ///< numeric values (float/integer/point/normal/rgb/...)
    std::vector<std::string> strings;  ///< string/texture/spectrum-file values
    std::vector<bool> bools;           ///< bool values
    SourceLocation location;           ///< where the parameter's declaration string is
    mutable bool used = false;         ///< set by the getters; unused ones are warned about
};

/// The parameters of one directive. Getters validate the declared type and count and throw
/// Error (with the parameter's file:line:column) when it does not fit; absent parameters
/// return the default.
class ParamSet {
public:
    void add(Param p);
    bool has(const std::string& name) const;
    /// The parameter named `name` (any type) or nullptr; does not mark it used.
    const Param* find(const std::string& name) const;
    /// The declared type of `name`, or "" if absent.
    std::string typeOf(const std::string& name) const;

    float getFloat(const std::string& name, float def) const;
    int getInt(const std::string& name, int def) const;
    bool getBool(const std::string& name, bool def) const;
    std::string getString(const std::string& name, const std::string& def) const;
    Vec3 getPoint(const std::string& name, Vec3 def) const;   ///< "point"/"point3"
    Vec3 getVector(const std::string& name, Vec3 def) const;  ///< "vector"/"vector3"/"normal"
    /// "rgb"/"color", or a constant "spectrum"/"blackbody" converted to RGB.
    Color getRGB(const std::string& name, Color def) const;
    /// The name given by a "texture NAME" parameter, if present.
    std::optional<std::string> getTextureName(const std::string& name) const;

    std::vector<float> getFloats(const std::string& name) const;
    std::vector<int> getInts(const std::string& name) const;
    std::vector<Vec3> getPoints(const std::string& name) const;   ///< "point P" -> triples
    std::vector<Vec3> getNormals(const std::string& name) const;  ///< "normal N" -> triples
    std::vector<std::string> getStrings(const std::string& name) const;

    /// Warns "file:line: unknown parameter 'x' for <context>" for every parameter no getter read.
    void warnUnused(const std::string& context) const;

    const std::vector<Param>& params() const { return m_params; }
    /// Location of the directive that owns this set (for errors about it as a whole).
    SourceLocation location;

private:
    std::vector<Param> m_params;
};

}  // namespace viscache
