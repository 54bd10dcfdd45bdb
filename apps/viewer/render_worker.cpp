#include "render_worker.h"

#include <tbb/task_arena.h>

#include <chrono>

#include "clock.h"
#include "viscache/cache/importance.h"
#include "viscache/cache/path_extension.h"
#include "viscache/cache/persistence.h"
#include "viscache/cache/refinement.h"
#include "viscache/render/frame_refinement.h"
#include "viscache/render/integrator_factory.h"
#include "viscache/render/progressive.h"
#include "viscache/render/render_metadata.h"
#include "viscache/util/log.h"

namespace viscache::view {

namespace {

/// Overlays are recomputed at most this often while records move (a few tenths of a second
/// of nearest-record queries at 640x360).
constexpr double kOverlayInterval = 1.0;
/// Points of the gamma variance plot kept.
constexpr size_t kVarianceHistory = 600;
/// A preview takes at most this many samples (a tenth of a second of bedroom's paths on two
/// cores); images this small get none.
constexpr int kPreviewSamples = 65536;

IntegratorSettings integratorSettings(const ViewSettings& v, const Scene& scene,
                                      int mapResolution) {
    IntegratorSettings is;
    is.kind = *parseIntegratorKind(v.integrator);  // view_settings refused other names
    is.path.maxDepth = v.maxDepth >= 0 ? v.maxDepth : scene.maxDepth;
    is.path.sampleSpacing = sampleSpacingFor(0);  // passes without end
    is.backend.fromBounce = v.cacheFromBounce;
    is.backend.lookup = *parseLookupMode(v.lookup);
    is.backend.shadows = parseCachedShadows(v.cacheShadowRays).value_or(CachedShadows::kUnchecked);
    is.refineSteps = v.refineSteps;
    VplChoices vpls;
    vpls.paths = v.vpls;
    vpls.visibility = *parseVplVisibility(v.irVisibility);
    is.ir = irSettingsFor(vpls, is.path, scene.sampler, mapResolution, v.refineSteps);
    return is;
}

}  // namespace

RenderWorker::RenderWorker(SceneSetup& setup, const CameraDesc& camera,
                           const ViewSettings& settings, uint64_t seed, int mapResolution,
                           const std::string& cacheFile, int threads)
    : m_setup(setup),
      m_width(setup.camera->width()),
      m_height(setup.camera->height()),
      m_seed(seed),
      m_mapResolution(mapResolution),
      m_threads(threads),
      m_cacheFile(cacheFile),
      m_newCamera(camera),
      m_newSettings(settings),
      m_requestedSettings(settings) {
    m_thread = std::thread([this] { run(); });
}

RenderWorker::~RenderWorker() {
    {
        std::lock_guard lock(m_mutex);
        m_quit = true;
    }
    m_abandon = true;
    m_wake.notify_all();
    m_thread.join();
}

uint64_t RenderWorker::setCamera(const CameraDesc& camera) {
    std::lock_guard lock(m_mutex);
    m_newCamera = camera;
    ++m_requests;
    m_abandon = true;
    m_wake.notify_all();
    return ++m_requestedGeneration;
}

uint64_t RenderWorker::setSettings(const ViewSettings& settings) {
    std::lock_guard lock(m_mutex);
    const bool restart = m_requestedSettings.rendersDifferently(settings);
    const bool overlayChanged = m_requestedSettings.overlay != settings.overlay;
    m_requestedSettings = settings;
    m_newSettings = settings;
    ++m_requests;
    if (restart) m_abandon = true;
    if (restart || overlayChanged) m_wake.notify_all();
    return restart ? ++m_requestedGeneration : m_requestedGeneration;
}

void RenderWorker::pick(float px, float py) {
    std::lock_guard lock(m_mutex);
    m_newPick = Vec2(px, py);
    ++m_requests;
}

uint64_t RenderWorker::requests() const {
    std::lock_guard lock(m_mutex);
    return m_requests;
}

std::optional<WorkerImage> RenderWorker::imageAfter(uint64_t serial) const {
    std::lock_guard lock(m_mutex);
    if (!m_image || m_image->serial <= serial) return std::nullopt;
    return m_image;
}

std::optional<std::vector<uint8_t>> RenderWorker::overlayAfter(uint64_t serial,
                                                               uint64_t* newSerial) const {
    std::lock_guard lock(m_mutex);
    if (m_overlaySerial <= serial) return std::nullopt;
    *newSerial = m_overlaySerial;
    return m_overlay;
}

CacheStatus RenderWorker::cacheStatus() const {
    std::lock_guard lock(m_mutex);
    return m_cacheStatus;
}

PickedRecord RenderWorker::picked() const {
    std::lock_guard lock(m_mutex);
    return m_picked;
}

std::string RenderWorker::status() const {
    std::lock_guard lock(m_mutex);
    return m_status;
}

std::future<void> RenderWorker::between(
    std::function<void(VisibilityCache* cache, const Scene& scene)> task) {
    std::packaged_task<void(VisibilityCache*, const Scene&)> t(std::move(task));
    std::future<void> f = t.get_future();
    std::lock_guard lock(m_mutex);
    m_tasks.push_back(std::move(t));
    ++m_requests;
    m_wake.notify_all();
    return f;
}

void RenderWorker::run() {
    tbb::task_arena arena(m_threads > 0 ? m_threads : tbb::task_arena::automatic);
    while (true) {
        bool restart;
        try {
            restart = applyRequests();
        } catch (const std::exception& e) {
            // A cache that did not fit, say: the panel shows it, and the settings stay as
            // they were asked for until the user changes them.
            std::lock_guard lock(m_mutex);
            m_status = std::string("error: ") + e.what();
            m_integrator.reset();
            restart = false;
        }
        {
            std::unique_lock lock(m_mutex);
            if (m_quit) return;
            if (!m_integrator) {  // nothing to render until the settings change
                m_wake.wait(lock, [&] { return m_quit || m_newSettings || !m_tasks.empty(); });
                continue;
            }
        }
        if (restart) {
            m_film->clear();
            m_passesSinceRestart = 0;
            m_restartedAt = secondsNow();
            m_hitsCurrent = false;
            m_overlayAt = -1e9;
        }
        ProgressiveSettings progressive;
        progressive.maxPasses = 1;
        progressive.firstPass = m_pass;
        progressive.seed = m_seed;
        progressive.sampler = m_setup.scene.sampler;
        progressive.showProgress = false;
        progressive.abandon = &m_abandon;
        double t0 = 0;
        RenderStats stats;
        try {
            // In the arena: overlays and previews use no more threads than the passes.
            arena.execute([&] {
                if (m_cache && m_settings.overlay != Overlay::kOff &&
                    secondsNow() - m_overlayAt > kOverlayInterval)
                    publishOverlay();
                if (m_pickedSlot) updatePicked();
                if (restart && m_settings.integrator != "ir") publishPreview();  // ir: frames
                t0 = secondsNow();
                stats = renderProgressive(*m_integrator, *m_film, progressive);
            });
        } catch (const std::exception& e) {
            // As for a failed setup: the panel says why, and rendering waits for new settings
            // (an exception leaving this thread would end the program).
            std::lock_guard lock(m_mutex);
            m_status = std::string("error: ") + e.what();
            m_integrator.reset();
            continue;
        }
        ++m_pass;
        if (stats.abandoned || stats.passes == 0) continue;
        ++m_passesSinceRestart;
        publishImage(secondsNow() - t0);
    }
}

bool RenderWorker::applyRequests() {
    std::optional<CameraDesc> camera;
    std::optional<ViewSettings> settings;
    std::optional<Vec2> pickAt;
    std::vector<std::packaged_task<void(VisibilityCache*, const Scene&)>> tasks;
    {
        std::lock_guard lock(m_mutex);
        camera.swap(m_newCamera);
        settings.swap(m_newSettings);
        pickAt.swap(m_newPick);
        tasks.swap(m_tasks);
        m_generation = m_requestedGeneration;
        m_appliedRequests = m_requests;
        m_abandon = false;
    }
    for (auto& t : tasks) t(m_cache.get(), m_setup.scene);
    bool restart = false;
    if (camera) {
        *m_setup.camera = PerspectiveCamera(*camera, m_width, m_height);
        if (m_integrator) m_integrator->viewChanged();
        restart = true;
    }
    if (settings) {
        const bool first = !m_integrator;
        const bool differs = first || m_settings.rendersDifferently(*settings);
        const bool newCache = first || m_settings.needsNewCache(*settings);
        const bool overlayOn =
            settings->overlay != Overlay::kOff && m_settings.overlay == Overlay::kOff;
        m_settings = *settings;
        if (differs) {
            rebuild(newCache);
            restart = true;
        }
        if (overlayOn) m_overlayAt = -1e9;
        if (m_settings.overlay != Overlay::kOff && !m_cache) buildCache();  // `path` renders on
    }
    if (pickAt && m_cache) {
        if (!m_hitsCurrent) {
            m_hits = tracePrimaryHits(*m_setup.accel, *m_setup.camera);
            m_hitsCurrent = true;
        }
        const int x = int(pickAt->x), y = int(pickAt->y);
        m_pickedSlot.reset();
        if (x >= 0 && y >= 0 && x < m_width && y < m_height) {
            const size_t i = size_t(y) * m_width + x;
            uint32_t slot;
            if (m_hits.distances[i] != kInfinity && m_cache->nearest(m_hits.points[i], 1, &slot)) {
                m_pickedSlot = slot;
                m_pickedSerial = m_cache->record(slot).serial;
            }
        }
        if (!m_pickedSlot) {
            std::lock_guard lock(m_mutex);
            m_picked = PickedRecord();
        }
    }
    return restart;
}

void RenderWorker::rebuild(bool newCache) {
    m_integrator.reset();  // it refers to the cache
    const IntegratorSettings is = integratorSettings(m_settings, m_setup.scene, m_mapResolution);
    const bool wantCache = is.needsCache() || m_settings.overlay != Overlay::kOff;
    if (newCache) {
        m_cache.reset();
        m_pickedSlot.reset();
    }
    if (wantCache && !m_cache) buildCache();
    if (m_cache) m_cache->setAlpha(m_settings.alpha);
    if (!m_film)
        m_film = std::make_unique<Film>(m_width, m_height, PixelFilter(m_setup.scene.filter));
    m_integrator = makeIntegrator(is, *m_setup.accel, *m_setup.camera, m_cache.get(), m_seed);
    std::lock_guard lock(m_mutex);
    m_status.clear();
    m_cacheStatus = CacheStatus();
}

void RenderWorker::buildCache() {
    {
        std::lock_guard lock(m_mutex);
        m_status = "building the cache";
    }
    if (!m_cacheFile.empty()) {
        m_cache = loadCache(m_cacheFile, m_setup.scene);
        m_cacheFile.clear();  // a later record count builds afresh
    } else {
        CacheConfig config;
        config.capacity = uint32_t(m_settings.records);
        config.mapResolution = m_mapResolution;
        config.alpha = m_settings.alpha;
        m_cache = std::make_unique<VisibilityCache>(config);
        CacheRefiner(*m_setup.accel, *m_cache, m_seed).build(*m_setup.camera);
    }
    std::lock_guard lock(m_mutex);
    m_status.clear();
}

void RenderWorker::publishOverlay() {
    if (!m_hitsCurrent) {
        m_hits = tracePrimaryHits(*m_setup.accel, *m_setup.camera);
        m_hitsCurrent = true;
    }
    updateImportance(*m_cache);  // gamma as of now, also where nothing refines
    const RecordValue value =
        m_settings.overlay == Overlay::kUtility ? RecordValue::kUtility : RecordValue::kImportance;
    std::vector<uint8_t> overlay = recordOverlay(*m_cache, m_hits, *m_setup.camera, value);
    m_overlayAt = secondsNow();
    std::lock_guard lock(m_mutex);
    m_overlay = std::move(overlay);
    ++m_overlaySerial;
}

void RenderWorker::updatePicked() {
    const uint32_t slot = *m_pickedSlot;
    PickedRecord p;
    // A record moved away by refinement leaves its slot to another: the pick ends with it.
    if (!m_cache || !m_cache->alive(slot) || m_cache->record(slot).serial != m_pickedSerial) {
        m_pickedSlot.reset();
    } else {
        const Record& r = m_cache->record(slot);
        p.valid = true;
        p.slot = slot;
        p.gamma = r.gamma;
        p.rho = r.rho;
        p.utility = m_cache->utility(slot);
        p.inView = m_setup.camera->project(r.p, &p.raster.x, &p.raster.y);
        for (uint32_t n : r.neighbours) {
            Vec2 q;
            if (n != kInvalidId && m_cache->alive(n) &&
                m_setup.camera->project(m_cache->record(n).p, &q.x, &q.y))
                p.neighbours.push_back(q);
        }
        p.distanceMap = distanceMapImage(*m_cache, slot);
        p.mapResolution = m_cache->layout().resolution();
    }
    std::lock_guard lock(m_mutex);
    m_picked = std::move(p);
}

void RenderWorker::publishPreview() {
    int block = 1;
    while (block < 16 && (m_width / block) * (m_height / block) > kPreviewSamples) block *= 2;
    if (block == 1) return;
    WorkerImage w;
    const double t0 = secondsNow();
    if (!renderPreview(*m_integrator, m_width, m_height, block, m_seed, &w.image, &m_abandon))
        return;
    w.preview = true;
    w.seconds = secondsNow() - m_restartedAt;
    w.samplesPerSecond =
        double(m_width / block) * (m_height / block) / std::max(1e-9, secondsNow() - t0);
    w.generation = m_generation;
    w.requests = m_appliedRequests;
    std::lock_guard lock(m_mutex);
    w.serial = ++m_imageSerial;
    m_image = std::move(w);
}

void RenderWorker::publishImage(double passSeconds) {
    WorkerImage w;
    w.image = m_film->toImage();
    w.passes = m_passesSinceRestart;
    w.seconds = secondsNow() - m_restartedAt;
    w.samplesPerSecond = passSeconds > 0 ? double(m_width) * m_height / passSeconds : 0.0;
    w.generation = m_generation;
    w.requests = m_appliedRequests;
    w.metadata =
        renderMetadata(m_setup.scene, *m_film,
                       {m_integrator->name(), m_passesSinceRestart, w.seconds, m_seed,
                        m_settings.maxDepth >= 0 ? m_settings.maxDepth : m_setup.scene.maxDepth,
                        m_setup.scene.sampler, false});
    std::lock_guard lock(m_mutex);
    w.serial = ++m_imageSerial;
    m_image = std::move(w);
    if (m_cache) {
        m_cacheStatus.present = true;
        m_cacheStatus.records = m_cache->size();
        m_cacheStatus.bytes = m_cache->bytes();
    }
    if (const FrameRefinement* r = m_integrator->refinement()) {
        m_cacheStatus.stepMs = 1e3 * r->stepSeconds();
        if (r->seconds() > 0) {  // from the first pass that refined on
            m_cacheStatus.gammaVariance.push_back(float(r->lastImportance().variance));
            if (m_cacheStatus.gammaVariance.size() > kVarianceHistory)
                m_cacheStatus.gammaVariance.erase(m_cacheStatus.gammaVariance.begin());
        }
        m_cacheStatus.recordsMoved = r->recordsMoved();
    }
}

}  // namespace viscache::view
