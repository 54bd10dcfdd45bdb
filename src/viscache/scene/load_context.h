#pragma once
// What factories need to know about where a directive came from.

#include <string>

#include "viscache/util/error.h"

namespace viscache {

/// Context for resolving files referenced by a directive.
struct LoadContext {
    std::string directory;      ///< directory of the file holding the directive ("" = cwd)
    bool ignoreMissing = false; ///< --ignore-missing: warn and fall back instead of failing
    SourceLocation location;    ///< the directive, for messages

    /// `path` made relative to `directory` unless it is absolute.
    std::string resolve(const std::string& path) const {
        if (path.empty() || path[0] == '/' || directory.empty()) return path;
        return directory + "/" + path;
    }
};

}  // namespace viscache
