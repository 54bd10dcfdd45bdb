#pragma once
// `viscache view --script FILE`: a sequence of actions, one a line, that the viewer runs in
// its real window and then exits (tests and figures; docs/viewer.md).

#include <string>
#include <vector>

namespace viscache::view {

/// One action of a script.
struct ScriptAction {
    enum class Kind {
        kMove,        ///< move DX DY DZ: camera space (x right, y up, z forward), world units
        kTurn,        ///< turn YAW PITCH: look around, degrees
        kOrbit,       ///< orbit DEG_X DEG_Y: about the picked point, or the one in the centre
        kReset,       ///< reset: the scene's camera again
        kSet,         ///< set KEY VALUE: a panel setting (view_settings.h)
        kOverlay,     ///< overlay importance|utility|off
        kPick,        ///< pick PX PY: as a click at window pixel (PX, PY): picks a record
        kWaitPasses,  ///< wait-passes N: until N more passes are shown
        kWaitFrames,  ///< wait-frames N: N window updates
        kScreenshot,  ///< screenshot FILE.png: the window as shown
        kSaveImage,   ///< save-image FILE.exr: the render (EXR with metadata, and a PNG)
        kSaveCache,   ///< save-cache FILE: the visibility cache
        kKeyframe,    ///< keyframe FILE: appends the camera to a camera-path file
        kQuit,        ///< quit
    };
    Kind kind;
    std::vector<double> numbers;  ///< move, turn, orbit, pick, wait-*
    std::string key, text;        ///< set's KEY and VALUE; overlay's mode; a file's path
    int line = 0;                 ///< in the script, for messages
};

/// Parses a script; Error with `name`:line for a malformed line. Relative file paths are
/// resolved against `baseDir` (the script's folder).
std::vector<ScriptAction> parseViewScript(const std::string& text, const std::string& name,
                                          const std::string& baseDir);
/// Reads and parses the script file `path`.
std::vector<ScriptAction> loadViewScript(const std::string& path);

}  // namespace viscache::view
