#pragma once
// Camera paths for moving-camera renders: keyframes that take effect at given passes.
//
// File format (text, one keyframe per line; '#' starts a comment):
//     PASS  EYE_X EYE_Y EYE_Z  LOOK_X LOOK_Y LOOK_Z  UP_X UP_Y UP_Z  FOV  [mirrored]
// From pass PASS on (0-based) the camera sits at EYE looking at LOOK with up vector UP and a
// field of view of FOV degrees (the shorter image axis, as in pbrt), until the next keyframe.
// Keyframes must be in increasing pass order. `mirrored` flips the image's x axis, as pbrt's
// `Scale -1 1 1` before `LookAt` does (cameras exported with a mirrored transform).

#include <string>
#include <vector>

#include "viscache/scene/scene.h"

namespace viscache {

/// One keyframe of a camera path.
struct CameraKeyframe {
    int pass = 0;
    Vec3 eye, target, up{0, 1, 0};
    float fovDegrees = 45.0f;
    bool mirrored = false;  ///< x flipped (pbrt's Scale -1 1 1 before LookAt)

    /// The camera this keyframe describes.
    CameraDesc camera() const;
};

/// Reads a camera path file; Error with file:line for malformed lines.
std::vector<CameraKeyframe> loadCameraPath(const std::string& path);
/// Parses camera path text (`name` is used in messages).
std::vector<CameraKeyframe> parseCameraPath(const std::string& text, const std::string& name);

/// Index of the keyframe in effect at `pass` (-1 before the first).
int keyframeAt(const std::vector<CameraKeyframe>& path, int pass);

}  // namespace viscache
