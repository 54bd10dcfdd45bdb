// `viscache bench ir`: instant radiosity with the three visibility modes at equal VPLs
// (paper 4.1, Figures 6 and 7): frame times, their breakdown, and the error of each mode's
// accumulated image against a converged `ir` image with exact visibility.

#include <chrono>
#include <filesystem>

#include "cache_options.h"
#include "commands.h"
#include "interrupt.h"
#include "ir_options.h"
#include "json_report.h"
#include "scene_options.h"
#include "viscache/analysis/image_metrics.h"
#include "viscache/render/film.h"
#include "viscache/render/progressive.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct BenchIrOptions {
    std::string scene;
    std::string json;
    std::string res = "160x90";
    std::string outDir;
    int frames = 4;
    int referenceFrames = 32;
    std::string reference;
    int maxDepth = -1;
    int refineSteps = 1;
    uint64_t seed = 1;
    IrOptions ir;
    CacheOptions cache;
    CommonOptions common;
};

using Clock = std::chrono::steady_clock;

nlohmann::json timingsMs(const IrTimings& t, int frames) {
    const double k = 1e3 / std::max(1, frames);
    return {{"refine", t.refine * k},   {"vpls", t.vpls * k},   {"maps", t.maps * k},
            {"assign", t.assign * k},   {"primary", t.primary * k}, {"shade", t.shade * k}};
}

int runBenchIr(const BenchIrOptions& o) {
    auto threads = applyCommonOptions(o.common);
    auto setup = openScene(o.scene, o.common, o.res);
    const Scene& scene = setup->scene;
    const EmbreeScene& accel = *setup->accel;
    const PerspectiveCamera& camera = *setup->camera;
    const int maxDepth = o.maxDepth >= 0 ? o.maxDepth : scene.maxDepth;
    // Before any rendering: a folder that cannot be made fails now, not after the reference.
    if (!o.outDir.empty()) std::filesystem::create_directories(o.outDir);
    const std::atomic<bool>& stop = installInterruptHandlers();
    PathTracerSettings paths;  // their depth; no ray differentials (as the reference's)
    paths.maxDepth = maxDepth;
    // Independent random numbers per pixel, as the reference's.
    const SamplerDesc random{SamplerType::kRandom, "random"};
    InstantRadiositySettings base =
        irSettings(o.ir, paths, random, o.cache.mapResolution, o.refineSteps);

    auto render = [&](VplVisibility mode, VisibilityCache* cache, int frames, uint64_t seed,
                      IrTimings* timings, double* seconds, double* vplsPerFrame,
                      bool assumeVisible = false) {
        InstantRadiositySettings s = base;
        s.visibility = mode;
        s.assumeVisible = assumeVisible;
        InstantRadiosity ir(accel, camera, s, cache, seed);
        ProgressiveSettings ps;
        ps.maxPasses = frames;
        ps.seed = seed;
        ps.showProgress = false;
        Film film(camera.width(), camera.height(), PixelFilter(setup->scene.filter));
        RenderStats stats = renderProgressive(ir, film, ps, &stop);
        if (stats.interrupted) throw Error("bench ir: interrupted");
        if (timings) *timings = ir.timings();
        if (seconds) *seconds = stats.seconds;
        if (vplsPerFrame) *vplsPerFrame = double(ir.totalVpls()) / std::max(1, ir.frames());
        return film.toImage();
    };

    // The converged image every mode is measured against: exact visibility, other VPLs.
    Image reference;
    double referenceSeconds = 0;
    if (!o.reference.empty()) {
        reference = loadImage(o.reference, false);
    } else {
        info("reference: ir with exact visibility, {} frames at {}x{}", o.referenceFrames,
             camera.width(), camera.height());
        reference = render(VplVisibility::kExact, nullptr, o.referenceFrames,
                           hashSeed(o.seed, 0x7265), nullptr, &referenceSeconds, nullptr);
        if (!o.outDir.empty()) writeImage(reference, o.outDir + "/ir-reference.exr");
    }

    // The cache is built once before the frames, as the paper precomputes it.
    auto t0 = Clock::now();
    VisibilityCache cache(cacheConfig(o.cache));
    CacheRefiner(accel, cache, o.seed).build(camera);
    const double buildSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    info("cache: {} records in {:.2f} s", cache.size(), buildSeconds);

    nlohmann::json modes = nlohmann::json::object();
    double frameMs[3] = {}, relMse[3] = {};
    double vplsPerFrame = 0;
    const VplVisibility all[] = {VplVisibility::kExact, VplVisibility::kShadowMap,
                                 VplVisibility::kCache};
    for (int m = 0; m < 3; ++m) {
        IrTimings t;
        double seconds = 0;
        // The same seed: every mode lights the same pixels from the same VPLs.
        Image image = render(all[m], all[m] == VplVisibility::kCache ? &cache : nullptr,
                             o.frames, o.seed, &t, &seconds, &vplsPerFrame);
        ImageErrors e = compareImages(image, reference);
        frameMs[m] = 1e3 * seconds / o.frames;
        relMse[m] = e.relMse;
        const std::string name = toString(all[m]);
        if (!o.outDir.empty()) writeImage(image, o.outDir + "/ir-" + name + ".exr");
        info("{}: {:.1f} ms per frame, relMSE {:.5f}", name, frameMs[m], e.relMse);
        modes[name] = {{"frame_ms", frameMs[m]},
                       {"phases_ms", timingsMs(t, o.frames)},
                       {"relmse", e.relMse},
                       {"rmse", e.rmse}};
    }

    // The same frames with every VPL visible: shading without any visibility work, the
    // floor of every mode's frame time in this renderer (and so a bound on the speedups).
    IrTimings visibleTimings;
    double visibleSeconds = 0;
    render(VplVisibility::kExact, nullptr, o.frames, o.seed, &visibleTimings, &visibleSeconds,
           nullptr, /*assumeVisible=*/true);
    const double visibleMs = 1e3 * visibleSeconds / o.frames;
    info("all visible: {:.1f} ms per frame (no visibility work)", visibleMs);
    modes["all_visible"] = {{"frame_ms", visibleMs},
                            {"phases_ms", timingsMs(visibleTimings, o.frames)}};

    nlohmann::json j = {
        {"bench", "ir"},
        {"scene", scene.source},
        {"width", camera.width()},
        {"height", camera.height()},
        {"threads", workerThreads()},
        {"vpl_paths_per_frame", o.ir.vpls},
        {"vpls_per_frame", vplsPerFrame},
        {"clamp", o.ir.clamp},
        {"pixel_end", !o.ir.noPixelEnd},
        {"max_depth", maxDepth},
        {"frames", o.frames},
        {"reference",
         o.reference.empty() ? fmt::format("ir exact, {} frames", o.referenceFrames) : o.reference},
        {"reference_s", referenceSeconds},
        {"map_resolution", o.cache.mapResolution},
        {"triangles", scene.triangleCount()},
        {"subdivide", o.common.subdivide},
        {"records", cache.size()},
        {"cache_build_s", buildSeconds},
        {"refine_steps_per_frame", base.refineSteps},
        {"frame_ms_exact", frameMs[0]},
        {"frame_ms_shadowmap", frameMs[1]},
        {"frame_ms_cache", frameMs[2]},
        {"speedup_cache_vs_shadowmap", frameMs[1] / frameMs[2]},
        {"speedup_cache_vs_exact", frameMs[0] / frameMs[2]},
        {"frame_ms_all_visible", visibleMs},
        {"speedup_bound_vs_shadowmap", frameMs[1] / visibleMs},
        {"relmse_exact", relMse[0]},
        {"relmse_shadowmap", relMse[1]},
        {"relmse_cache", relMse[2]},
        {"modes", modes},
    };
    writeJsonReport(j, o.json);
    return 0;
}

}  // namespace

void addBenchIrCommand(CLI::App& bench, int& exitCode) {
    auto o = std::make_shared<BenchIrOptions>();
    CLI::App* cmd = bench.add_subcommand(
        "ir", "Instant radiosity: exact, shadow-map and cached VPL visibility at equal VPLs");
    cmd->add_option("scene", o->scene, "Scene file (default: the built-in Cornell box)");
    cmd->add_option("--json", o->json, "Write the report here (default: standard output)");
    cmd->add_option("--res", o->res, "Image size WxH")->capture_default_str();
    cmd->add_option("--frames", o->frames, "Frames rendered with each mode")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--reference-frames", o->referenceFrames,
                    "Frames of the exact-visibility reference (other VPLs)")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    cmd->add_option("--reference", o->reference,
                    "Converged ir image to measure against instead of rendering one")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out-dir", o->outDir, "Write each mode's image (and the reference) here");
    cmd->add_option("--max-depth", o->maxDepth, "Maximum bounces (default: the scene's)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--refine-steps", o->refineSteps, "Cache refinement steps per frame")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
    addIrOptions(*cmd, o->ir, /*withVisibility=*/false);
    addCacheOptions(*cmd, o->cache);
    addCommonOptions(*cmd, o->common);
    cmd->callback([o, &exitCode] { exitCode = runBenchIr(*o); });
}

}  // namespace viscache::cli
