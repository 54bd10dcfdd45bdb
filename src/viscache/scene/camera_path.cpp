#include "viscache/scene/camera_path.h"

#include <cmath>
#include <sstream>

#include "viscache/util/error.h"
#include "viscache/util/text_file.h"

namespace viscache {

CameraDesc CameraKeyframe::camera() const {
    CameraDesc desc;
    desc.cameraToWorld = Transform::lookAt(eye, target, up).inverse();
    // pbrt's `Scale -1 1 1` before `LookAt`: the world-to-camera transform mirrored in x.
    if (mirrored) desc.cameraToWorld = desc.cameraToWorld * Transform::scale(Vec3(-1, 1, 1));
    desc.fovDegrees = fovDegrees;
    return desc;
}

std::vector<CameraKeyframe> parseCameraPath(const std::string& text, const std::string& name) {
    std::vector<CameraKeyframe> path;
    std::istringstream lines(text);
    std::string line;
    for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
        if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream in(line);
        CameraKeyframe k;
        if (!(in >> std::ws) || in.eof()) continue;  // blank line
        SourceLocation where{name, lineNo, 0};
        if (!(in >> k.pass >> k.eye.x >> k.eye.y >> k.eye.z >> k.target.x >> k.target.y >>
              k.target.z >> k.up.x >> k.up.y >> k.up.z >> k.fovDegrees))
            throw Error(where, "expected PASS, eye (3 numbers), look-at (3), up (3) and fov");
        std::string extra;
        if (in >> extra) {
            if (extra != "mirrored")
                throw Error(where, "unexpected '" + extra + "' after the fov (expected nothing or 'mirrored')");
            k.mirrored = true;
            if (in >> extra) throw Error(where, "unexpected '" + extra + "' after 'mirrored'");
        }
        if (k.pass < 0) throw Error(where, "the pass index must not be negative");
        if (!path.empty() && k.pass <= path.back().pass)
            throw Error(where, "keyframes must be in increasing pass order");
        if (!(k.fovDegrees > 0.0f && k.fovDegrees < 180.0f))
            throw Error(where, "the field of view must be between 0 and 180 degrees");
        Vec3 forward = k.target - k.eye;
        if (!(length(forward) > 0.0f) || !(length(cross(k.up, forward)) > 0.0f))
            throw Error(where, "eye and look-at coincide, or up is parallel to the view direction");
        path.push_back(k);
    }
    if (path.empty()) throw Error(SourceLocation{name, 0, 0}, "the camera path has no keyframes");
    return path;
}

std::vector<CameraKeyframe> loadCameraPath(const std::string& path) {
    return parseCameraPath(readTextFile(path, "camera path"), path);
}

int keyframeAt(const std::vector<CameraKeyframe>& path, int pass) {
    int index = -1;
    for (size_t i = 0; i < path.size() && path[i].pass <= pass; ++i) index = int(i);
    return index;
}

}  // namespace viscache
