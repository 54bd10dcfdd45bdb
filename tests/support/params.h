#pragma once
// Scene parameters built inline for the factory tests (what the parser would hand over for
// `"type name" [values]`).

#include <string>
#include <utility>
#include <vector>

#include "viscache/scene/params.h"

namespace viscache::test {

/// A numeric parameter: `type` is "float", "integer", "rgb", "point3", ...
inline Param numberParam(const std::string& type, const std::string& name,
                         std::vector<double> values) {
    Param p;
    p.type = type;
    p.name = name;
    p.numbers = std::move(values);
    return p;
}

/// A one-string parameter: `type` is "string" or "texture".
inline Param stringParam(const std::string& type, const std::string& name,
                         const std::string& value) {
    Param p;
    p.type = type;
    p.name = name;
    p.strings = {value};
    return p;
}

/// A one-value "bool" parameter.
inline Param boolParam(const std::string& name, bool value) {
    Param p;
    p.type = "bool";
    p.name = name;
    p.bools = {value};
    return p;
}

}  // namespace viscache::test
