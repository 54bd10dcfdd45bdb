#pragma once
// Bare mesh files (OBJ, PLY, glTF, ...) as complete scenes: Assimp reads the geometry, and
// the scene around it (material, camera, light) is made up so it renders at once.

#include <string>

#include "viscache/scene/scene.h"
#include "viscache/scene/scene_loader.h"

namespace viscache {

/// Loads every triangle of the mesh file at `path` (node transforms applied) with a grey
/// matte, a camera framing its bounds and a constant white environment. Throws
/// MissingFileError if the file is absent and Error (naming the file) if Assimp fails.
/// The scene is not finalized.
Scene importMesh(const std::string& path, const LoadOptions& options = {});

/// A camera looking at the box [lo, hi] from a 3/4 view (front, right, above; +y up) from
/// far enough that the box's bounding sphere fits in `fovDegrees` (the shorter image axis).
CameraDesc frameBounds(Vec3 lo, Vec3 hi, float fovDegrees = 40.0f);

}  // namespace viscache
