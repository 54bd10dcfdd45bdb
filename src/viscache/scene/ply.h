#pragma once
// Our own PLY reader (ascii, binary little and big endian). Written defensively because it
// reads untrusted files and is fuzzed: every count in the header is checked against the
// bytes the file actually holds before anything is allocated or read.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "viscache/util/math.h"

namespace viscache {

/// Triangles read from a PLY file, in the file's own coordinates.
struct PlyMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  ///< empty unless the vertices have nx ny nz
    std::vector<Vec2> uvs;      ///< empty unless the vertices have u v (or s t, texture_u ...)
    std::vector<uint32_t> indices;  ///< three per triangle; quads and polygons are split
};

/// Reads the PLY file at `path`. Throws MissingFileError (at no location) if it is absent and
/// Error naming the file (and the element) if it is malformed, truncated or unsupported.
PlyMesh readPly(const std::string& path);

/// Parses PLY bytes held in memory; `name` names the file in messages.
PlyMesh parsePly(std::string_view data, const std::string& name);

}  // namespace viscache
