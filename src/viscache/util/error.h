#pragma once
// Errors carry their context (file:line:column) so the CLI can print one clear line.

#include <stdexcept>
#include <string>

namespace viscache {

/// Where something came from in an input file; line/column are 1-based, 0 when unknown.
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;

    /// "file:line:column" (parts that are unknown are omitted).
    std::string toString() const {
        std::string s = file.empty() ? std::string("<input>") : file;
        // Appended piecewise: `":" + std::to_string(n)` trips GCC 12's false -Wrestrict.
        if (line > 0) {
            s += ':';
            s += std::to_string(line);
        }
        if (line > 0 && column > 0) {
            s += ':';
            s += std::to_string(column);
        }
        return s;
    }
};

/// Any error caused by user input (scene files, meshes, textures, CLI values).
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
    Error(const SourceLocation& where, const std::string& message)
        : std::runtime_error(where.toString() + ": " + message) {}
};

/// A file referenced by the input does not exist (recoverable with --ignore-missing).
class MissingFileError : public Error {
public:
    MissingFileError(const SourceLocation& where, const std::string& path)
        : Error(where, "referenced file not found: " + path), m_path(path) {}
    /// With a complete message of its own, locations included (several absent files
    /// reported together).
    MissingFileError(const std::string& path, const std::string& message)
        : Error(message), m_path(path) {}
    /// The absent file (the first one, when several are reported together).
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

}  // namespace viscache
