// Fuzzes the PLY reader (ascii and both binary byte orders) through parsePly, which readPly
// calls on a file's bytes. A viscache::Error is the expected outcome of malformed input;
// anything else (a crash, a sanitizer report, a huge allocation, a hang) is a bug.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "viscache/scene/ply.h"
#include "viscache/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const std::string_view bytes(reinterpret_cast<const char*>(data), size);
        viscache::PlyMesh mesh = viscache::parsePly(bytes, "fuzz.ply");
        // What the mesh builder relies on: every index names a vertex.
        for (uint32_t i : mesh.indices)
            if (i >= mesh.positions.size()) __builtin_trap();
        if ((!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) ||
            (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) ||
            mesh.indices.size() % 3 != 0)
            __builtin_trap();
    } catch (const viscache::Error&) {
    }
    return 0;
}
