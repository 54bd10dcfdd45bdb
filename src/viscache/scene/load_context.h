#pragma once
// What factories need to know about where a directive came from, and the one policy for
// referenced files that are absent.

#include <memory>
#include <string>
#include <vector>

#include "viscache/util/error.h"

namespace viscache {

/// Absent files found while loading one scene, so that all of them are reported together.
struct MissingFiles {
    struct Entry {
        SourceLocation where;  ///< the directive or parameter that references the file
        std::string path;      ///< as written in the scene file
    };
    std::vector<Entry> entries;

    /// Throws one MissingFileError naming every entry (does nothing when there are none).
    void throwIfAny() const;
};

/// Context for resolving files referenced by a directive.
struct LoadContext {
    std::string directory;      ///< directory of the file holding the directive ("" = cwd)
    bool ignoreMissing = false; ///< --ignore-missing: warn and fall back instead of failing
    SourceLocation location;    ///< the directive, for messages
    /// Where absent files are collected when not ignoring them (null: throw at the first).
    std::shared_ptr<MissingFiles> missing;

    /// `path` made relative to `directory` unless it is absolute.
    std::string resolve(const std::string& path) const {
        if (path.empty() || path[0] == '/' || directory.empty()) return path;
        return directory + "/" + path;
    }

    /// Applies the policy for an absent file `written` (as in the scene), referenced at
    /// `where`: with ignoreMissing a warning saying `fallback` ("the shape is skipped"); else
    /// it is collected for one error at the end of loading, or thrown at once without a
    /// collector. Returns when the caller should fall back.
    void reportMissing(const SourceLocation& where, const std::string& written,
                       const std::string& fallback) const;
};

}  // namespace viscache
