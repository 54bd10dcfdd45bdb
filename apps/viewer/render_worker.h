#pragma once
// The viewer's renderer: a thread that renders progressive passes of the current camera and
// settings and publishes each pass's image, restarting (and giving up a pass under way) when
// either changes. Everything that reads or refines the visibility cache runs on this thread,
// between passes, so the UI thread never waits for a pass and never sees a cache half
// refined.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "view_settings.h"
#include "viscache/analysis/cache_view.h"
#include "viscache/cache/visibility_cache.h"
#include "viscache/render/film.h"
#include "viscache/render/integrator.h"
#include "viscache/render/scene_setup.h"

namespace viscache::view {

/// A published image and how it came about.
struct WorkerImage {
    Image image;                  ///< linear RGB, the film's current estimate
    int passes = 0;               ///< since the last restart (0: a preview, before the first pass)
    bool preview = false;         ///< a quick look, fewer samples than pixels (renderPreview)
    double seconds = 0;           ///< since the last restart (setup of a new cache included)
    double samplesPerSecond = 0;  ///< of the last pass
    uint64_t generation = 0;      ///< the restart it belongs to (RenderWorker::restarts)
    uint64_t serial = 0;          ///< increases with every image published
    uint64_t requests = 0;   ///< the UI's requests applied before its pass (RenderWorker::requests)
    ImageMetadata metadata;  ///< for an EXR of it
};

/// The cache as the panel shows it.
struct CacheStatus {
    bool present = false;
    uint32_t records = 0;
    size_t bytes = 0;
    double stepMs = 0;                 ///< a refinement step's time (running estimate)
    uint64_t recordsMoved = 0;         ///< since the cache was built
    std::vector<float> gammaVariance;  ///< per pass that refined, the latest last
};

/// The record picked by a click, for the panel and the links drawn over the image.
struct PickedRecord {
    bool valid = false;
    uint32_t slot = 0;
    float gamma = 0, rho = 0, utility = 0;
    Vec2 raster;  ///< where it is in the image (if inView)
    bool inView = false;
    std::vector<Vec2> neighbours;      ///< raster positions of its linked records in view
    std::vector<uint8_t> distanceMap;  ///< R x R RGBA (analysis/cache_view.h)
    int mapResolution = 0;
};

/// Renders `setup`'s scene on a thread of its own until destroyed.
class RenderWorker {
public:
    /// Starts rendering from `camera` with `settings`. `setup` must outlive the worker.
    /// `mapResolution` sizes the cache's maps; `cacheFile` (may be empty) is a saved cache to
    /// start from; `threads` (0: all) limits the render's threads.
    RenderWorker(SceneSetup& setup, const CameraDesc& camera, const ViewSettings& settings,
                 uint64_t seed, int mapResolution, const std::string& cacheFile, int threads);
    /// Gives up the pass under way and joins the thread.
    ~RenderWorker();
    RenderWorker(const RenderWorker&) = delete;
    RenderWorker& operator=(const RenderWorker&) = delete;

    /// Restarts from `camera`; returns the generation whose images show it.
    uint64_t setCamera(const CameraDesc& camera);
    /// Takes new settings; restarts (and returns the new generation) only where they render
    /// differently.
    uint64_t setSettings(const ViewSettings& settings);
    /// Picks the record nearest to what raster position (px, py) sees.
    void pick(float px, float py);

    /// Requests made so far (camera, settings, picks, tasks): an image whose `requests` is at
    /// least this one's value was rendered after all of them took effect.
    uint64_t requests() const;
    /// The latest image, if it is newer than `serial`.
    std::optional<WorkerImage> imageAfter(uint64_t serial) const;
    /// The latest overlay (RGBA, the image's size), if newer than `serial`; its serial in
    /// `*newSerial`.
    std::optional<std::vector<uint8_t>> overlayAfter(uint64_t serial, uint64_t* newSerial) const;
    CacheStatus cacheStatus() const;
    PickedRecord picked() const;
    /// What the renderer is doing beyond passes ("building the cache"), or an error; empty
    /// while it renders.
    std::string status() const;

    /// Runs `task` on the render thread between passes (it may read and write the cache);
    /// the future holds its exception if it threw.
    std::future<void> between(std::function<void(VisibilityCache* cache, const Scene& scene)> task);

    int width() const { return m_width; }
    int height() const { return m_height; }

private:
    void run();
    /// Applies what the UI asked for since the last pass: true if the image restarts.
    bool applyRequests();
    void rebuild(bool newCache);
    /// Builds the cache from the current camera, or loads the --cache file the first time.
    void buildCache();
    void publishOverlay();
    void updatePicked();
    void publishImage(double passSeconds);
    /// After a restart: a preview of one sample per few pixels, shown while the first pass
    /// renders (path and cache-path at sizes where a pass takes a while).
    void publishPreview();

    SceneSetup& m_setup;
    const int m_width, m_height;
    const uint64_t m_seed;
    const int m_mapResolution;
    const int m_threads;
    std::string m_cacheFile;

    // Owned by the render thread.
    ViewSettings m_settings;
    std::unique_ptr<VisibilityCache> m_cache;
    std::unique_ptr<Integrator> m_integrator;
    std::unique_ptr<Film> m_film;
    PrimaryHits m_hits;
    bool m_hitsCurrent = false;
    int m_pass = 0, m_passesSinceRestart = 0;
    double m_restartedAt = 0, m_overlayAt = -1e9;
    uint64_t m_generation = 0;
    uint64_t m_appliedRequests = 0;
    std::optional<uint32_t> m_pickedSlot;
    uint32_t m_pickedSerial = 0;

    // Shared with the UI thread, under m_mutex.
    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_quit = false;
    std::optional<CameraDesc> m_newCamera;
    std::optional<ViewSettings> m_newSettings;
    std::optional<Vec2> m_newPick;
    uint64_t m_requestedGeneration = 0;
    uint64_t m_requests = 0;
    ViewSettings m_requestedSettings;
    std::vector<std::packaged_task<void(VisibilityCache*, const Scene&)>> m_tasks;
    std::optional<WorkerImage> m_image;
    uint64_t m_imageSerial = 0;
    std::vector<uint8_t> m_overlay;
    uint64_t m_overlaySerial = 0;
    CacheStatus m_cacheStatus;
    PickedRecord m_picked;
    std::string m_status;

    std::atomic<bool> m_abandon{false};
    std::thread m_thread;
};

}  // namespace viscache::view
