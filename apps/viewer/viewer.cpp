#include "viewer.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "clock.h"
#include "tone_map.h"
#include "viewer_app.h"
#include "viscache/cache/persistence.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

namespace viscache::view {

namespace {

/// The window is redrawn at most this often (no display's vsync paces a virtual one).
constexpr double kFrameSeconds = 1.0 / 60.0;
/// Passes a keyframe appended from the viewer lasts in the camera-path file.
constexpr int kKeyframePasses = 64;
/// Degrees the view turns per pixel the mouse moves.
constexpr float kLookDegreesPerPixel = 0.2f;
/// A press that moves less than this many pixels is a click (picks a record).
constexpr double kClickPixels = 3.0;

void reportError(const std::string& message) {
    std::fprintf(stderr, "error: %s\n", message.c_str());
}

}  // namespace

void Texture::upload(int w, int h, const uint8_t* rgba) {
    if (!id) glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (w != width || h != height) {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        width = w;
        height = h;
    } else {
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
}

Texture::~Texture() {
    if (id) glDeleteTextures(1, &id);
}

bool displayAvailable() {
    auto set = [](const char* name) {
        const char* v = std::getenv(name);
        return v && *v;
    };
    return set("DISPLAY") || set("WAYLAND_DISPLAY");
}

ViewerApp::ViewerApp(GLFWwindow* window, SceneSetup& setup, const ViewerOptions& options)
    : m_window(window),
      m_setup(setup),
      m_options(options),
      m_settings(options.settings),
      m_camera(setup.scene.camera),
      m_recordsField(options.settings.records) {
    if (!(m_settings.speed > 0)) {  // a fifth of the scene's size per second
        const Vec3 extent = setup.accel->boundsMax() - setup.accel->boundsMin();
        m_settings.speed = std::max(0.2f * length(extent), 1e-3f);
    }
    m_worker =
        std::make_unique<RenderWorker>(setup, m_camera.desc(), m_settings, options.seed,
                                       options.mapResolution, options.cacheFile, options.threads);
    if (!options.script.empty())
        m_script = std::make_unique<ScriptRunner>(loadViewScript(options.script), options.script);
}

ViewerApp::ImageRect ViewerApp::imageRect() const {
    // Right of the panel, as large as fits, centred.
    int w, h;
    glfwGetWindowSize(m_window, &w, &h);
    const float areaW = std::max(1.0f, float(w) - kPanelWidth), areaH = std::max(1.0f, float(h));
    ImageRect r;
    r.scale = std::min(areaW / float(m_worker->width()), areaH / float(m_worker->height()));
    r.x0 = kPanelWidth + 0.5f * (areaW - r.scale * float(m_worker->width()));
    r.y0 = 0.5f * (areaH - r.scale * float(m_worker->height()));
    return r;
}

bool ViewerApp::toRaster(double x, double y, Vec2* raster) const {
    const ImageRect r = imageRect();
    raster->x = float((x - r.x0) / r.scale);
    raster->y = float((y - r.y0) / r.scale);
    return raster->x >= 0 && raster->y >= 0 && raster->x < m_worker->width() &&
           raster->y < m_worker->height();
}

std::optional<Vec3> ViewerApp::hitAt(Vec2 raster) const {
    const PerspectiveCamera camera(m_camera.desc(), m_worker->width(), m_worker->height());
    SurfaceHit hit;
    if (!m_setup.accel->intersect(camera.generateRay(raster.x, raster.y), &hit))
        return std::nullopt;
    return hit.p;
}

void ViewerApp::apply(const ScriptAction& a) {
    using Kind = ScriptAction::Kind;
    switch (a.kind) {
        case Kind::kMove:
            m_camera.move(Vec3(float(a.numbers[0]), float(a.numbers[1]), float(a.numbers[2])));
            cameraChanged();
            break;
        case Kind::kTurn:
            m_camera.turn(float(a.numbers[0]), float(a.numbers[1]));
            cameraChanged();
            break;
        case Kind::kOrbit: {
            // About the picked point, else what the image's centre shows, else a point ahead.
            std::optional<Vec3> pivot = m_pivot;
            if (!pivot) pivot = hitAt(Vec2(0.5f * m_worker->width(), 0.5f * m_worker->height()));
            if (!pivot) pivot = m_camera.eye() + m_camera.forward();
            m_camera.orbit(*pivot, float(a.numbers[0]), float(a.numbers[1]));
            cameraChanged();
            break;
        }
        case Kind::kReset:
            m_camera.reset();
            m_pivot.reset();
            cameraChanged();
            break;
        case Kind::kSet:
            setViewSetting(m_settings, a.key, a.text);
            settingsChanged();
            break;
        case Kind::kOverlay:
            m_settings.overlay = parseOverlay(a.text);
            settingsChanged();
            break;
        case Kind::kPick: {
            const Vec2 window(float(a.numbers[0]), float(a.numbers[1]));
            Vec2 raster;
            if (!toRaster(window.x, window.y, &raster))
                throw Error(fmt::format("pick {} {}: outside the image", window.x, window.y));
            m_pivot = hitAt(raster);
            m_worker->pick(raster.x, raster.y);
            break;
        }
        case Kind::kSaveImage:
            saveImage(a.text);
            break;
        case Kind::kSaveCache:
            saveCache(a.text);
            break;
        case Kind::kKeyframe:
            appendKeyframe(a.text);
            break;
        default:
            break;  // waits, screenshots and quit are the runner's
    }
}

void ViewerApp::saveImage(const std::string& exrPath) {
    if (!m_shown) throw Error("save-image " + exrPath + ": no pass has been shown yet");
    writeImage(m_shown->image, exrPath, m_shown->metadata);
    const std::string png = std::filesystem::path(exrPath).replace_extension(".png").string();
    writeImage(m_shown->image, png);
    m_message = "saved " + exrPath + " and " + png;
    info("{}", m_message);
}

void ViewerApp::saveCache(const std::string& path) {
    // On the render thread, between passes: the cache is not being refined while it is written.
    std::future<void> done = m_worker->between([path](VisibilityCache* cache, const Scene& scene) {
        if (!cache) throw Error("save-cache " + path + ": the current settings use no cache");
        viscache::saveCache(*cache, scene, path);
    });
    done.get();
    m_message = "saved the cache to " + path;
    info("{}", m_message);
}

void ViewerApp::appendKeyframe(const std::string& path) {
    int pass = 0;
    if (std::filesystem::exists(path)) pass = loadCameraPath(path).back().pass + kKeyframePasses;
    const CameraKeyframe k = m_camera.keyframe(pass);
    std::ofstream f(path, std::ios::app);
    f << fmt::format(
        "{} {:.6g} {:.6g} {:.6g}  {:.6g} {:.6g} {:.6g}  {:.6g} {:.6g} {:.6g}  {:.6g}{}\n", k.pass,
        k.eye.x, k.eye.y, k.eye.z, k.target.x, k.target.y, k.target.z, k.up.x, k.up.y, k.up.z,
        k.fovDegrees, k.mirrored ? " mirrored" : "");
    if (!f) throw Error(path + ": cannot append the keyframe");
    m_message = fmt::format("keyframe at pass {} appended to {}", pass, path);
    info("{}", m_message);
}

void ViewerApp::handleInput(double dt) {
    const ImGuiIO& io = ImGui::GetIO();
    double x, y;
    glfwGetCursorPos(m_window, &x, &y);
    const double dx = x - m_mouseX, dy = y - m_mouseY;
    m_mouseX = x;
    m_mouseY = y;
    bool moved = false;
    if (!io.WantCaptureMouse) {
        const bool right = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        const bool middle = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
        const bool left = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        const bool alt = glfwGetKey(m_window, GLFW_KEY_LEFT_ALT) == GLFW_PRESS;
        // Right drag: look around. Middle drag or Alt + left drag: orbit the picked point.
        if (right && m_looking && (dx != 0 || dy != 0)) {
            m_camera.turn(float(dx) * kLookDegreesPerPixel, float(-dy) * kLookDegreesPerPixel);
            moved = true;
        }
        m_looking = right;
        const bool orbit = middle || (left && alt);
        if (orbit && m_orbiting && (dx != 0 || dy != 0)) {
            std::optional<Vec3> pivot = m_pivot;
            if (!pivot) pivot = hitAt(Vec2(0.5f * m_worker->width(), 0.5f * m_worker->height()));
            if (pivot) {
                m_camera.orbit(*pivot, float(-dx) * kLookDegreesPerPixel,
                               float(dy) * kLookDegreesPerPixel);
                moved = true;
            }
        }
        m_orbiting = orbit;
        // Left click (without Alt, and without dragging): pick the record under the cursor.
        if (left && !m_leftDown) {
            m_pressX = x;
            m_pressY = y;
        }
        if (!left && m_leftDown && !alt && std::abs(x - m_pressX) < kClickPixels &&
            std::abs(y - m_pressY) < kClickPixels) {
            Vec2 raster;
            if (toRaster(x, y, &raster)) {
                m_pivot = hitAt(raster);
                m_worker->pick(raster.x, raster.y);
            }
        }
        m_leftDown = left;
        if (io.MouseWheel != 0)
            m_settings.speed =
                clamp(m_settings.speed * std::pow(1.25f, io.MouseWheel), 1e-4f, 1e4f);
    }
    if (!io.WantCaptureKeyboard) {
        auto down = [&](int key) { return glfwGetKey(m_window, key) == GLFW_PRESS; };
        // ImGui 1.86 (Debian 12) names few keys: presses are edges of GLFW's key state.
        auto pressed = [&](int key) {
            const bool now = down(key), before = m_keysDown.count(key) > 0;
            if (now)
                m_keysDown.insert(key);
            else
                m_keysDown.erase(key);
            return now && !before;
        };
        Vec3 d(float(down(GLFW_KEY_D)) - float(down(GLFW_KEY_A)),
               float(down(GLFW_KEY_E)) - float(down(GLFW_KEY_Q)),
               float(down(GLFW_KEY_W)) - float(down(GLFW_KEY_S)));
        if (d.x != 0 || d.y != 0 || d.z != 0) {
            const float boost = down(GLFW_KEY_LEFT_SHIFT) ? 4.0f : 1.0f;
            m_camera.move(d * (m_settings.speed * boost * float(dt)));
            moved = true;
        }
        if (pressed(GLFW_KEY_R)) {
            m_camera.reset();
            m_pivot.reset();
            moved = true;
        }
        if (pressed(GLFW_KEY_O)) {
            m_settings.overlay = Overlay((int(m_settings.overlay) + 1) % 3);
            settingsChanged();
        }
        try {
            if (pressed(GLFW_KEY_P))
                saveImage(fmt::format("{}-{}.exr", m_options.outPrefix, ++m_saved));
            if (pressed(GLFW_KEY_C))
                saveCache(fmt::format("{}-{}.vcache", m_options.outPrefix, ++m_saved));
            if (pressed(GLFW_KEY_K)) appendKeyframe(m_options.outPrefix + "-camera-path.txt");
        } catch (const Error& e) {
            m_message = std::string("error: ") + e.what();
        }
    }
    if (moved) cameraChanged();
}

void ViewerApp::pollWorker(double t) {
    if (auto image = m_worker->imageAfter(m_shown ? m_shown->serial : 0)) {
        m_shown = std::move(image);
        m_displayDirty = true;
        if (m_script)
            m_script->imageShown(m_shown->generation, m_shown->requests, m_shown->serial,
                                 m_shown->preview, t);
    }
    if (m_shown && m_displayDirty) {
        const std::vector<uint8_t> rgba =
            toneMap(m_shown->image, m_settings.exposure, m_settings.toneMap);
        m_image.upload(m_shown->image.width, m_shown->image.height, rgba.data());
        m_displayDirty = false;
    }
    uint64_t serial;
    if (auto overlay = m_worker->overlayAfter(m_overlaySerial, &serial)) {
        m_overlaySerial = serial;
        m_overlay.upload(m_worker->width(), m_worker->height(), overlay->data());
        m_overlayValid = true;
    }
    m_picked = m_worker->picked();
    if (m_picked.valid)
        m_distanceMap.upload(m_picked.mapResolution, m_picked.mapResolution,
                             m_picked.distanceMap.data());
}

void ViewerApp::drawImage() {
    if (!m_image.id) return;
    const ImageRect r = imageRect();
    const float scale = r.scale;
    const ImVec2 p0(r.x0, r.y0);
    const ImVec2 p1(p0.x + scale * float(m_worker->width()),
                    p0.y + scale * float(m_worker->height()));
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    draw->AddImage(ImTextureID(intptr_t(m_image.id)), p0, p1);
    // The overlay over the image at 75%: the cells and dots, with the shading showing through.
    if (m_settings.overlay != Overlay::kOff && m_overlayValid)
        draw->AddImage(ImTextureID(intptr_t(m_overlay.id)), p0, p1, ImVec2(0, 0), ImVec2(1, 1),
                       IM_COL32(255, 255, 255, 190));
    if (m_picked.valid && m_picked.inView) {
        auto at = [&](Vec2 r) { return ImVec2(p0.x + r.x * scale, p0.y + r.y * scale); };
        for (Vec2 n : m_picked.neighbours)
            draw->AddLine(at(m_picked.raster), at(n), IM_COL32(255, 80, 40, 255), 2.0f);
        draw->AddCircleFilled(at(m_picked.raster), 5.0f, IM_COL32(255, 80, 40, 255));
    }
}

void ViewerApp::takeScreenshot() {
    int w, h;
    glfwGetFramebufferSize(m_window, &w, &h);
    std::vector<uint8_t> pixels(size_t(w) * h * 3), flipped(pixels.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    const size_t row = size_t(w) * 3;
    for (int y = 0; y < h; ++y)  // OpenGL's rows start at the bottom
        std::copy_n(&pixels[size_t(h - 1 - y) * row], row, &flipped[size_t(y) * row]);
    writeDisplayImage(m_screenshotPath, w, h, 3, flipped.data());
    info("screenshot {}", m_screenshotPath);
}

int ViewerApp::run(const std::atomic<bool>& stop) {
    double last = secondsNow();
    while (!glfwWindowShouldClose(m_window) && !stop.load()) {
        const double frameStart = secondsNow();
        if (m_script) m_script->frameStarted(frameStart);
        glfwPollEvents();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handleInput(frameStart - last);
        last = frameStart;
        pollWorker(frameStart);
        drawImage();
        drawPanel();
        ImGui::Render();
        int w, h;
        glfwGetFramebufferSize(m_window, &w, &h);
        glViewport(0, 0, w, h);
        glClearColor(0.08f, 0.08f, 0.08f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (!m_screenshotDone) {
            takeScreenshot();
            m_screenshotDone = true;
        }
        glfwSwapBuffers(m_window);
        if (m_script) {
            try {
                if (!m_script->step(*this, secondsNow())) break;
            } catch (const std::exception& e) {
                reportError(e.what());
                return 1;
            }
        }
        const double left = kFrameSeconds - (secondsNow() - frameStart);
        if (left > 0) std::this_thread::sleep_for(std::chrono::duration<double>(left));
    }
    if (m_script) {
        if (!m_options.log.empty()) m_script->writeLog(m_options.log);
        info("{}", m_script->summary());
    }
    return 0;
}

int runViewer(SceneSetup& setup, const ViewerOptions& options, const std::atomic<bool>& stop) {
    if (!displayAvailable()) {
        reportError(kNoDisplayMessage);
        return 1;
    }
    glfwSetErrorCallback(
        [](int code, const char* message) { warn("GLFW error {}: {}", code, message); });
    if (!glfwInit()) {
        reportError("view: cannot open a window (GLFW found no usable display)");
        return 1;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    const std::string title = "viscache view: " + setup.scene.source;
    GLFWwindow* window = glfwCreateWindow(int(kPanelWidth) + setup.camera->width(),
                                          std::max(kMinWindowHeight, setup.camera->height()),
                                          title.c_str(), nullptr, nullptr);
    if (!window) {
        glfwTerminate();
        reportError("view: cannot open a window with OpenGL 3.3");
        return 1;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(0);  // kFrameSeconds paces the loop
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename =
        nullptr;  // the panel's layout is not written into the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    int status = 1;
    try {
        ViewerApp app(window, setup, options);
        status = app.run(stop);
    } catch (const std::exception& e) {
        reportError(e.what());
        status = 1;
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace viscache::view
