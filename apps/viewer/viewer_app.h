#pragma once
// The viewer's window and what it holds (viewer.cpp: the window, input and script;
// viewer_panel.cpp: the settings and statistics panel).

#include <atomic>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "fly_camera.h"
#include "render_worker.h"
#include "script_runner.h"
#include "viewer.h"

struct GLFWwindow;

namespace viscache::view {

/// An RGBA texture of the size last uploaded.
struct Texture {
    unsigned id = 0;
    int width = 0, height = 0;
    void upload(int w, int h, const uint8_t* rgba);
    ~Texture();
};

/// The panel's column at the window's left; the image fills the rest.
inline constexpr float kPanelWidth = 330.0f;
/// The window is at least this tall, so the panel fits beside a wide, flat image.
inline constexpr int kMinWindowHeight = 720;

class ViewerApp : public ScriptHost {
public:
    ViewerApp(GLFWwindow* window, SceneSetup& setup, const ViewerOptions& options);

    /// The window loop; returns the exit status.
    int run(const std::atomic<bool>& stop);

    // ScriptHost
    void apply(const ScriptAction& action) override;
    uint64_t requestedGeneration() const override { return m_requested; }
    uint64_t requests() const override { return m_worker->requests(); }
    void requestScreenshot(const std::string& path) override {
        m_screenshotPath = path;
        m_screenshotDone = false;
    }
    bool screenshotDone() const override { return m_screenshotDone; }

private:
    void handleInput(double dt);
    void pollWorker(double now);
    void drawImage();
    void drawPanel();
    void takeScreenshot();
    void cameraChanged() { m_requested = m_worker->setCamera(m_camera.desc()); }
    void settingsChanged() {
        m_requested = std::max(m_requested, m_worker->setSettings(m_settings));
    }
    /// Raster position in the render of window position (x, y) (window coordinates);
    /// false outside the image.
    bool toRaster(double x, double y, Vec2* raster) const;
    /// Where the image is drawn in the window: top left corner and pixels per image pixel.
    struct ImageRect {
        float x0, y0, scale;
    };
    ImageRect imageRect() const;
    /// What the ray through raster position `raster` of the current camera hits.
    std::optional<Vec3> hitAt(Vec2 raster) const;
    void saveImage(const std::string& exrPath);
    void saveCache(const std::string& path);
    void appendKeyframe(const std::string& path);

    GLFWwindow* m_window;
    SceneSetup& m_setup;
    ViewerOptions m_options;
    ViewSettings m_settings;
    FlyCamera m_camera;
    std::unique_ptr<RenderWorker> m_worker;
    uint64_t m_requested = 0;

    std::optional<WorkerImage> m_shown;
    bool m_displayDirty = true;  // exposure or tone curve changed
    Texture m_image, m_overlay, m_distanceMap;
    uint64_t m_overlaySerial = 0;
    bool m_overlayValid = false;
    PickedRecord m_picked;
    std::optional<Vec3> m_pivot;  // the picked point orbits turn about
    int m_saved = 0;              // numbers the files saved from the panel
    int m_recordsField;           // the panel's record count while it is edited

    // Mouse state
    bool m_looking = false, m_orbiting = false, m_leftDown = false;
    double m_mouseX = 0, m_mouseY = 0, m_pressX = 0, m_pressY = 0;
    std::set<int> m_keysDown;  // GLFW keys held at the last frame

    std::unique_ptr<ScriptRunner> m_script;
    std::string m_screenshotPath;
    bool m_screenshotDone = true;
    std::string m_message;  // the panel's last line (saved files, errors)
};

}  // namespace viscache::view
