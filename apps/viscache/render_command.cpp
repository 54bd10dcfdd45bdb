// `viscache render`: progressive rendering of a scene to EXR + PNG.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>


#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_report.h"
#include "cache_options.h"
#include "frame_files.h"
#include "interrupt.h"
#include "mpi_job.h"
#include "ir_options.h"
#include "scene_options.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/render/film.h"
#include "viscache/cache/persistence.h"
#include "viscache/render/cache_path_tracer.h"
#include "viscache/render/integrator_factory.h"
#include "viscache/render/path_tracer.h"
#include "viscache/render/progressive.h"
#include "viscache/render/render_metadata.h"
#include "viscache/scene/camera_path.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/simd.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct RenderOptions {
    std::string scene;
    std::string integrator = "path";
    int spp = 0;
    double time = 0;
    std::string res;
    std::string filter;
    FilterSampling filterSampling = FilterSampling::kSplat;
    std::string sampler;  ///< --sampler (empty: the scene's)
    int maxDepth = -1;
    uint64_t seed = 0;
    std::string out = "viscache.exr";
    std::string stats;
    CommonOptions common;
    // cache-path
    int cacheFromBounce = 2;
    std::string lookup = "snap";
    std::string cacheShadowRays = "unchecked";
    int checkedBounces = 1;
    float gapScale = CacheBackendSettings{}.gapScale;
    int split = 0;  ///< --split N or auto (kAutoSplit); 0: each integrator's default
    int refineSteps = -1;
    std::string cacheFile, saveCache;
    std::string cameraPath;
    std::string framesOut;  ///< --frames-out PATTERN: each keyframe's passes into a file of its own
    CacheOptions cache;
    IrOptions ir;
};

LookupMode parseLookup(const std::string& s) {
    if (std::optional<LookupMode> mode = parseLookupMode(s)) return *mode;
    throw Error("--lookup " + s + ": expected snap, snap-paper, march or oracle");
}

/// The EXR and PNG paths for --out (whichever it names, the other goes beside it).
std::pair<std::string, std::string> outputPaths(const std::string& out) {
    std::filesystem::path p(out);
    std::string ext = p.extension().string();
    if (ext == ".exr") return {out, p.replace_extension(".png").string()};
    if (ext == ".png") return {std::filesystem::path(out).replace_extension(".exr").string(), out};
    throw UsageError("--out " + out + ": expected a file name ending in .exr or .png");
}

/// A film as the EXR at `exrPath` (with `meta`) and the PNG at `pngPath`.
void writeFilm(const Film& film, const std::string& exrPath, const std::string& pngPath,
               const ImageMetadata& meta) {
    const Image image = film.toImage();
    writeImage(image, exrPath, meta);
    writeImage(image, pngPath);
}

/// --frames-out: keyframe k's passes, from its pass to the next keyframe's (the last one's to
/// `spp`), into frameFileName(pattern, k). The ranks of a job take frames k = rank, rank + N,
/// ...; each renders its frames whole and writes them, so a frame is the same whichever rank
/// rendered it. Returns the exit status.
int renderFrames(const RenderOptions& o, const MpiJob& job, SceneSetup& setup,
                 Integrator& integrator, ProgressiveSettings progressive, const PixelFilter& filter,
                 int spp, int maxDepth, const std::atomic<bool>& stop) {
    const std::vector<CameraKeyframe> path = loadCameraPath(o.cameraPath);
    if (path.back().pass >= spp)
        throw UsageError(fmt::format("--frames-out: the last keyframe of {} starts at pass {}, not "
                                     "before --spp {}: its frame would have no passes",
                                     o.cameraPath, path.back().pass, spp));
    const int width = setup.camera->width(), height = setup.camera->height();
    progressive.beforePass = {};
    bool interrupted = false;
    for (size_t k = size_t(job.rank()); k < path.size() && !interrupted; k += size_t(job.size())) {
        const int end = k + 1 < path.size() ? path[k + 1].pass : spp;
        *setup.camera = PerspectiveCamera(path[k].camera(), width, height);
        integrator.viewChanged();
        progressive.firstPass = path[k].pass;
        progressive.maxPasses = end - path[k].pass;
        Film film(width, height, filter, o.filterSampling);
        const RenderStats stats = renderProgressive(integrator, film, progressive, &stop);
        interrupted = stats.interrupted;
        ImageMetadata meta = renderMetadata(
            setup.scene, film,
            {integrator.name(), stats.passes, stats.seconds, o.seed, maxDepth, progressive.sampler,
             stats.interrupted, job.size()});
        meta["viscache:frame"] = std::to_string(k);
        meta["viscache:camera_path"] = o.cameraPath;
        auto [exrPath, pngPath] = outputPaths(frameFileName(o.framesOut, int(k)));
        writeFilm(film, exrPath, pngPath, meta);
        info("frame {} of {}: {} ({} spp in {:.2f} s)", k + 1, path.size(), exrPath, stats.passes,
             stats.seconds);
    }
    interrupted = job.anyRank(interrupted);
    return interrupted ? interruptedExitCode() : 0;
}

/// The integrator's settings from the command line and the scene (its depth, its sampler).
IntegratorSettings integratorSettings(const RenderOptions& o, IntegratorKind kind,
                                      const Scene& scene, const SamplerDesc& sampler, int spp) {
    PathTracerSettings path;
    path.maxDepth = o.maxDepth >= 0 ? o.maxDepth : scene.maxDepth;
    path.sampleSpacing = sampleSpacingFor(spp);
    path.splitCount = o.split;  // 0: each integrator's default
    IntegratorSettings is;
    is.kind = kind;
    is.path = path;
    is.backend.fromBounce = o.cacheFromBounce;
    is.backend.lookup = parseLookup(o.lookup);
    is.backend.shadows = *parseCachedShadows(o.cacheShadowRays);  // checked by CLI11
    is.backend.checkedBounces = o.checkedBounces;
    is.backend.gapScale = o.gapScale;
    is.refineSteps = o.refineSteps;
    is.ir = irSettings(o.ir, path, sampler, o.cache.mapResolution, o.refineSteps);
    return is;
}

/// The cache an integrator renders from, loaded or built from the scene camera before the
/// render, and the seconds that took (sending it to the ranks included).
struct PreparedCache {
    std::unique_ptr<VisibilityCache> cache;
    double seconds = 0;
};

PreparedCache prepareCache(const RenderOptions& o, const MpiJob& job, const SceneSetup& setup) {
    PreparedCache result;
    auto t0 = std::chrono::steady_clock::now();
    if (job.rank() > 0) {
        // Rank 0's cache comes below.
    } else if (!o.cacheFile.empty()) {
        result.cache = loadCache(o.cacheFile, setup.scene);
    } else {
        result.cache = std::make_unique<VisibilityCache>(cacheConfig(o.cache));
        CacheRefiner(*setup.accel, *result.cache, o.seed).build(*setup.camera);
    }
    // Each rank then refines its own copy from its own passes' utility (docs/distributed.md).
    if (job.distributed()) result.cache = shareCache(job, std::move(result.cache), setup.scene);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    info("cache: {} records ({} bytes) in {:.2f} s", result.cache->size(), result.cache->bytes(),
         result.seconds);
    return result;
}

/// --camera-path without --frames-out: the camera moves between passes, and each move
/// restarts the accumulation and tells the integrator.
void followCameraPath(const std::string& file, PerspectiveCamera* camera, Integrator* integrator,
                      ProgressiveSettings& progressive) {
    std::vector<CameraKeyframe> path = loadCameraPath(file);
    const int width = camera->width(), height = camera->height();
    progressive.beforePass = [path, camera, integrator, width, height, current = -1](
                                 int pass, Film& f) mutable {
        int k = keyframeAt(path, pass);
        if (k < 0 || k == current) return;
        *camera = PerspectiveCamera(path[size_t(k)].camera(), width, height);
        integrator->viewChanged();
        f.clear();
        current = k;
    };
}

/// A render's statistics across the ranks of a job (one process: a job of one).
struct JobRenderStats {
    RenderStats stats;     ///< the job's: every rank's passes, from the common start
    double ownSeconds = 0;     ///< this rank's own passes
    double reduceSeconds = 0;  ///< its wait for the other ranks' films and their sum
};

/// Renders this rank's passes into `film`, then sums the ranks' films on rank 0.
JobRenderStats renderAcrossRanks(const MpiJob& job, Integrator& integrator, Film& film,
                                 const ProgressiveSettings& progressive, int spp,
                                 const std::atomic<bool>& stop) {
    using Clock = std::chrono::steady_clock;
    auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    JobRenderStats r;
    job.barrier();  // the ranks start together: the render's time is the job's
    const auto renderStart = Clock::now();
    // A rank with no pass of its own (more ranks than samples) only takes part in the sums.
    if (progressive.maxPasses > 0 || spp == 0)
        r.stats = renderProgressive(integrator, film, progressive, &stop);
    r.ownSeconds = r.stats.seconds;
    const auto reduceStart = Clock::now();
    job.reduceFilm(film);
    r.stats.interrupted = job.anyRank(r.stats.interrupted);
    r.reduceSeconds = since(reduceStart);
    if (job.distributed()) {
        r.stats.seconds = since(renderStart);
        r.stats.passes = int(film.samplesPerPixel());  // every rank's, on rank 0
    }
    return r;
}

/// Samples per second of a render, in millions.
double megasamplesPerSecond(const RenderStats& stats, const Film& film) {
    return stats.seconds > 0
               ? double(stats.passes) * film.width() * film.height() / stats.seconds * 1e-6
               : 0.0;
}

/// What --stats writes: the render, its setup and, by integrator, its lookups or phases.
nlohmann::json renderStatsJson(const RenderOptions& o, const MpiJob& job, const SceneSetup& setup,
                               const Integrator& integrator, const Film& film,
                               const JobRenderStats& r, const PreparedCache& cache, int maxDepth,
                               const SamplerDesc& sampler, const std::string& exrPath) {
    const Scene& scene = setup.scene;
    const RenderStats& stats = r.stats;
    const auto* cachePath = dynamic_cast<const CachePathTracer*>(&integrator);
    nlohmann::json j = {
        {"scene", scene.source},
        {"integrator", integrator.name()},
        {"width", film.width()},
        {"height", film.height()},
        {"spp", film.samplesPerPixel()},
        {"passes", stats.passes},
        {"render_s", stats.seconds},
        {"load_s", setup.loadSeconds},
        {"bvh_build_s", setup.buildSeconds},
        {"triangles", scene.triangleCount()},
        {"subdivide", o.common.subdivide},
        {"filter", toString(film.filter().desc().type)},
        {"filter_sampling", toString(film.sampling())},
        {"sampler", sampler.name},
        {"lights", scene.lights.size()},
        {"max_depth", maxDepth},
        {"seed", o.seed},
        {"non_finite_samples", stats.nonFinite},
        {"interrupted", stats.interrupted},
        {"msamples_per_s", megasamplesPerSecond(stats, film)},
        {"warnings", warningCount()},
        {"output", exrPath},
        {"cache_s", cache.seconds},
        {"refine_s", cachePath ? cachePath->refineSeconds() : 0.0},
        {"isa", simdTarget()},
        {"threads", workerThreads()},  // per rank
        {"ranks", job.size()},
        // Rank 0's own passes, and its wait for the other ranks' films and their sum.
        {"rank0_render_s", r.ownSeconds},
        {"reduce_s", r.reduceSeconds},
    };
    j.update(splitReport(integrator));
    if (cachePath) {
        j.update(cacheBackendReport(cachePath->settings().backend));
        // Thread time per cached lookup inside this render, against bench throughput's
        // lookup_ns (the same lookups on their own).
        const LookupStats l = cachePath->lookupStats();
        auto perLookup = [](double seconds, uint64_t n) { return n ? 1e9 * seconds / double(n) : 0.0; };
        auto share = [](uint64_t part, uint64_t n) { return n ? double(part) / double(n) : 0.0; };
        j["lookup_ns"] = {
            {"extension", perLookup(l.extensionSeconds, l.extensions)},
            // The two kinds of snap apart (bench throughput's snap and snap_paper).
            {"extension_checked", perLookup(l.checkedSeconds, l.checkedExtensions)},
            {"extension_paper", perLookup(l.extensionSeconds - l.checkedSeconds,
                                          l.extensions - l.checkedExtensions)},
            {"light_sample", perLookup(l.lightSeconds, l.lightSamples)}};
        j["lookups"] = {{"extensions", l.extensions},
                        {"extensions_exact_fraction", share(l.extensionsExact, l.extensions)},
                        {"light_samples", l.lightSamples},
                        {"light_samples_exact_fraction", share(l.lightSamplesExact, l.lightSamples)},
                        {"seconds", l.extensionSeconds + l.lightSeconds}};
    }
    if (const auto* ir = dynamic_cast<const InstantRadiosity*>(&integrator)) {
        const IrTimings& t = ir->timings();
        j["ir"] = {{"visibility", toString(ir->settings().visibility)},
                   {"vpl_paths_per_frame", ir->settings().vplPaths},
                   {"vpls_per_frame", ir->frames() ? double(ir->totalVpls()) / ir->frames() : 0.0},
                   {"clamp", ir->settings().clamp},
                   {"uncaptured_queries", ir->uncapturedQueries()},
                   {"seconds", {{"refine", t.refine}, {"vpls", t.vpls}, {"maps", t.maps},
                                {"assign", t.assign}, {"primary", t.primary},
                                {"shade", t.shade}}}};
    }
    return j;
}

/// Rank 0's outputs of a render: the image (EXR with its metadata, and PNG), the cache where
/// --save-cache asks for it, and --stats.
void writeRenderOutputs(const RenderOptions& o, const MpiJob& job, const SceneSetup& setup,
                        const Integrator& integrator, const Film& film, const JobRenderStats& r,
                        const PreparedCache& cache, int maxDepth, const SamplerDesc& sampler) {
    const Scene& scene = setup.scene;
    const RenderStats& stats = r.stats;
    auto [exrPath, pngPath] = outputPaths(o.out);
    ImageMetadata meta = renderMetadata(scene, film,
                                        {integrator.name(), stats.passes, stats.seconds, o.seed,
                                         maxDepth, sampler, stats.interrupted, job.size()});
    if (cache.cache && !o.saveCache.empty()) saveCache(*cache.cache, scene, o.saveCache);
    writeFilm(film, exrPath, pngPath, meta);
    if (stats.nonFinite > 0)
        warn("{} samples were NaN or infinite and were discarded", stats.nonFinite);
    info("wrote {} and {}: {} spp in {:.2f} s ({:.2f} Msamples/s)", exrPath, pngPath,
         stats.passes, stats.seconds, megasamplesPerSecond(stats, film));
    if (o.stats.empty()) return;
    const nlohmann::json j = renderStatsJson(o, job, setup, integrator, film, r, cache, maxDepth,
                                             sampler, exrPath);
    std::ofstream f(o.stats);
    if (!(f << j.dump(2) << "\n")) throw Error(o.stats + ": cannot write the statistics file");
}

int renderOnRank(const RenderOptions& o, const MpiJob& job) {
    // From the start: a signal while the scene loads or the cache builds still ends in an
    // image (of the passes done, maybe none) and the signal's exit status.
    const std::atomic<bool>& stop = installInterruptHandlers();
    const auto threads = applyCommonOptions(o.common);  // --threads holds while it lives
    if (job.rank() > 0) {  // rank 0 speaks for the job
        setQuiet(true);
        setWarningsShown(false);
    }
    const std::optional<IntegratorKind> kind = parseIntegratorKind(o.integrator);
    if (!kind)
        throw UsageError("--integrator " + o.integrator +
                         ": unknown integrator (available: path, cache-path, ir)");
    outputPaths(o.out);  // a wrong --out fails before the scene loads

    auto setup = openScene(o.scene, o.common, o.res);
    const Scene& scene = setup->scene;
    const int width = setup->camera->width(), height = setup->camera->height();
    const int spp = o.spp > 0 ? o.spp : (o.time > 0 ? 0 : scene.pixelSamples);
    const SamplerDesc sampler = samplerFor(scene, o.sampler);
    const IntegratorSettings is = integratorSettings(o, *kind, scene, sampler, spp);
    const int maxDepth = is.path.maxDepth;
    PreparedCache cache;
    if (is.needsCache()) cache = prepareCache(o, job, *setup);
    std::unique_ptr<Integrator> integrator =
        makeIntegrator(is, *setup->accel, *setup->camera, cache.cache.get(), o.seed);

    ProgressiveSettings progressive;
    progressive.maxPasses = spp;
    progressive.timeLimit = o.time;
    progressive.seed = o.seed;
    progressive.sampler = sampler;
    // An MPI job's ranks take the next pass of the one sequence from a counter on rank 0.
    std::optional<MpiJob::PassCounter> passes;
    if (job.distributed() && o.framesOut.empty()) {
        passes.emplace(job, spp);
        progressive.nextPass = [&passes] { return passes->next(); };
    }
    info("{}: {} triangles, {} lights, {}x{}, max depth {}, {}", scene.source,
         scene.triangleCount(), scene.lights.size(), width, height, maxDepth,
         (o.time > 0 ? fmt::format("{} s", o.time) : fmt::format("{} spp", spp)) +
             (job.distributed() ? fmt::format(" on {} ranks", job.size()) : ""));

    if (!o.framesOut.empty()) {
        if (spp <= 0) throw UsageError("--frames-out needs a sample count (--spp), not --time");
        return renderFrames(o, job, *setup, *integrator, progressive,
                            pixelFilterFor(scene, o.filter), spp, maxDepth, stop);
    }
    if (!o.cameraPath.empty()) followCameraPath(o.cameraPath, setup->camera.get(), integrator.get(), progressive);
    Film film(width, height, pixelFilterFor(scene, o.filter), o.filterSampling);
    const JobRenderStats r = renderAcrossRanks(job, *integrator, film, progressive, spp, stop);
    const RenderStats& stats = r.stats;
    if (job.rank() > 0) return stats.interrupted ? interruptedExitCode() : 0;

    writeRenderOutputs(o, job, *setup, *integrator, film, r, cache, maxDepth, sampler);
    if (stats.interrupted) {
        info("render interrupted after {} passes; the image so far was saved", stats.passes);
        return interruptedExitCode();
    }
    return 0;
}

int runRender(const RenderOptions& o) {
    MpiJob job;
    if (!job.distributed()) return renderOnRank(o, job);
    try {
        return renderOnRank(o, job);
    } catch (const std::exception& e) {
        // The other ranks would wait for this one in the next collective call: end them all.
        std::fprintf(stderr, "error: rank %d of %d: %s\n", job.rank(), job.size(), e.what());
        job.abort(dynamic_cast<const UsageError*>(&e) ? 2 : 1);
    }
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a scene (default: the built-in Cornell box)");
    cmd->add_option("scene", o->scene, "pbrt-v3 scene or mesh file (OBJ, PLY, glTF)");
    cmd->add_option("--integrator", o->integrator, "Integrator: path, cache-path or ir")
        ->capture_default_str();
    auto* spp = cmd->add_option("--spp", o->spp, "Samples per pixel (default: the scene's)")
                    ->check(CLI::Range(1, 1 << 24));
    cmd->add_option("--time", o->time, "Render for this many seconds instead of a sample count")
        ->check(CLI::Range(1e-3, 1e7))
        ->excludes(spp);
    cmd->add_option("--res", o->res, "Image size WxH (keeps the field of view)");
    addFilterOption(*cmd, o->filter, o->filterSampling);
    addSamplerOption(*cmd, o->sampler);
    cmd->add_option("--max-depth", o->maxDepth, "Maximum number of bounces (default: the scene's)")
        ->check(CLI::Range(0, 100000));
    cmd->add_option("--seed", o->seed, "Random seed: the same seed gives the same image");
    cmd->add_option("--out,-o", o->out, "Output image (.exr; a .png is written beside it)")
        ->capture_default_str();
    cmd->add_option("--stats", o->stats, "Write render statistics as JSON to this file");
    addCommonOptions(*cmd, o->common);
    cmd->add_option("--cache-from-bounce", o->cacheFromBounce,
                    "cache-path: path extensions from this bounce on use the cache")
        ->check(CLI::Range(1, 2))
        ->capture_default_str();
    cmd->add_option("--lookup", o->lookup,
                    "cache-path: snap (checked by the record's map), snap-paper (the paper's, "
                    "unchecked), march or oracle (exact rays)")
        ->check(CLI::IsMember({"snap", "snap-paper", "march", "oracle"}))
        ->capture_default_str();
    cmd->add_option("--checked-bounces", o->checkedBounces,
                    "cache-path, --lookup snap: the first N cached bounces are checked snaps, "
                    "deeper ones snap as the paper does")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    cmd->add_option("--cache-shadow-rays", o->cacheShadowRays,
                    "cache-path: light samples of cached bounces use the cache: those past the "
                    "checked bounces (checked snaps' vertices lie on the true surface and trace "
                    "exact shadow rays), every cached bounce's (on), or none (off)")
        ->check(CLI::IsMember({"unchecked", "on", "off"}))
        ->capture_default_str();
    cmd->add_option("--gap-scale", o->gapScale,
                    "cache-path: a vertex reached by a segment shorter than this times the "
                    "cache's record spacing lies in a gap too narrow for the cache: its "
                    "extension and light samples are exact rays (0: never)")
        ->check(CLI::Range(0.0f, 1000.0f))
        ->capture_default_str();
    addSplitOption(*cmd, o->split,
                   "path and cache-path: each path goes on as N independent continuations from "
                   "the first bounce cache-path answers unchecked (path: bounce 2), or auto: N "
                   "chosen as it renders from its own variances and times (default: auto for "
                   "cache-path, 1 for path)");
    cmd->add_option("--refine-steps", o->refineSteps,
                    "cache-path: refinement steps between passes (default: a tenth of the time for "
                    "the first 16 passes after the camera moves, then less as it stays); ir with "
                    "cache visibility: per frame (default 1)")
        ->check(CLI::Range(0, 1000000));
    cmd->add_option("--camera-path", o->cameraPath,
                    "Keyframes (pass eye look-at up fov per line, see docs/camera_path.md) that "
                    "move the camera between passes")
        ->check(CLI::ExistingFile);
    cmd->add_option("--frames-out", o->framesOut,
                    "With --camera-path: each keyframe's passes into an image of its own, named "
                    "from this pattern (%d or %04d: the keyframe's index, e.g. frames/f%04d.exr); "
                    "the ranks of an MPI job share the frames")
        ->needs("--camera-path")
        ->check([](const std::string& p) {
            try {
                checkFramePattern(p);
            } catch (const UsageError& e) {
                return std::string(e.what());
            }
            return std::string();
        });
    cmd->add_option("--cache", o->cacheFile, "cache-path: start from this saved cache");
    cmd->add_option("--save-cache", o->saveCache, "cache-path: save the refined cache here");
    addCacheOptions(*cmd, o->cache);
    addIrOptions(*cmd, o->ir);
    cmd->callback([o, &exitCode] { exitCode = runRender(*o); });
}

}  // namespace viscache::cli
