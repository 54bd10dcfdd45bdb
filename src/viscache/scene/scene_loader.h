#pragma once
// Entry point for loading any supported scene file.

#include <string>

#include "viscache/scene/scene.h"

namespace viscache {

/// Options for loading scenes.
struct LoadOptions {
    /// Referenced files that are absent become warnings: missing meshes are skipped and
    /// missing textures fall back to a constant (default: such a file is an error).
    bool ignoreMissing = false;
};

/// Loads `path`: a pbrt-v3 scene (.pbrt), or a bare mesh (.obj, .ply, .gltf, .glb, ...)
/// framed by an automatic camera under a constant white environment. Throws Error with
/// file:line:column context. The returned scene is finalized.
Scene loadScene(const std::string& path, const LoadOptions& options = {});

/// Parses pbrt-v3 text held in memory; relative paths resolve against `directory`.
/// `name` is used as the file name in messages.
Scene loadPbrtString(const std::string& text, const std::string& name = "<string>",
                     const std::string& directory = "", const LoadOptions& options = {});

}  // namespace viscache
