#pragma once
// `viscache view`: the progressive renderer in a window (GLFW, OpenGL 3.3 core through
// libepoxy, Dear ImGui), with the cache's importance and records made visible; scriptable
// for tests and figures (docs/viewer.md).

#include <atomic>
#include <cstdint>
#include <string>

#include "view_settings.h"
#include "viscache/render/scene_setup.h"

namespace viscache::view {

/// What `viscache view` was asked for beyond the scene.
struct ViewerOptions {
    ViewSettings settings;  ///< the panel's starting values
    std::string script;     ///< --script FILE: run its actions, then exit (empty: interactive)
    std::string log;        ///< --log FILE: frame times and move latencies as JSON
    std::string cacheFile;  ///< --cache FILE: start from a saved cache
    std::string outPrefix = "view";  ///< saved images, caches and camera paths are named from it
    uint64_t seed = 0;
    int mapResolution = 128;
    int threads = 0;  ///< render threads (0: all cores)
};

/// True when a window can be opened: an X11 DISPLAY or a Wayland display is set.
bool displayAvailable();
/// What `view` says where displayAvailable() is false.
inline constexpr const char* kNoDisplayMessage =
    "view: no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set); use "
    "`viscache render`, or run under xvfb-run";

/// Opens the window over `setup` (its camera is the starting view) and runs until the window
/// is closed, the script ends or `stop` becomes true. Returns the exit status: 0, or 1 when
/// the window could not be opened or a script action failed (the message is printed).
int runViewer(SceneSetup& setup, const ViewerOptions& options, const std::atomic<bool>& stop);

}  // namespace viscache::view
