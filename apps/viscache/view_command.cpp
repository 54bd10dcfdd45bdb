// `viscache view`: the progressive renderer in a window (apps/viewer, docs/viewer.md).
#include <cstdio>

#include "cache_options.h"
#include "commands.h"
#include "interrupt.h"
#include "scene_options.h"
#include "view_script.h"
#include "view_settings.h"
#ifdef VISCACHE_HAVE_VIEWER
#include "viewer.h"
#endif

namespace viscache::cli {

namespace {

struct ViewCommandOptions {
    std::string scene;
    std::string res;
    std::string integrator = "path";
    CommonOptions common;
    CacheOptions cache;
#ifdef VISCACHE_HAVE_VIEWER
    view::ViewerOptions viewer;
#endif
};

int runView(ViewCommandOptions& o) {
#ifndef VISCACHE_HAVE_VIEWER
    (void)o;
    std::fprintf(stderr,
                 "error: view: this viscache was built without the viewer "
                 "(-DVISCACHE_BUILD_VIEWER=OFF)\n");
    return 1;
#else
    // Before the scene loads: without a display there is nothing to wait for.
    if (!view::displayAvailable()) {
        std::fprintf(stderr, "error: %s\n", view::kNoDisplayMessage);
        return 1;
    }
    const std::atomic<bool>& stop = installInterruptHandlers();
    auto threads = applyCommonOptions(o.common);
    view::setViewSetting(o.viewer.settings, "integrator", o.integrator);
    const CacheConfig config = cacheConfig(o.cache);
    o.viewer.settings.records = int(config.capacity);
    o.viewer.settings.alpha = config.alpha;
    o.viewer.mapResolution = config.mapResolution;
    o.viewer.threads = o.common.threads;
    if (!o.viewer.script.empty()) view::loadViewScript(o.viewer.script);  // its errors first
    auto setup = openScene(o.scene, o.common, o.res);
    const int status = view::runViewer(*setup, o.viewer, stop);
    return stop.load() ? interruptedExitCode() : status;
#endif
}

}  // namespace

void addViewCommand(CLI::App& app, int& exitCode) {
    auto o = std::make_shared<ViewCommandOptions>();
    CLI::App* cmd = app.add_subcommand(
        "view", "Render progressively in a window, with the cache made visible (docs/viewer.md)");
    cmd->add_option("scene", o->scene,
                    "pbrt-v3 scene or mesh file (default: the built-in Cornell box)");
    cmd->add_option("--res", o->res,
                    "Image size WxH (keeps the field of view; default: the scene's)");
    cmd->add_option("--integrator", o->integrator,
                    "Integrator to start with: path, cache-path or ir")
        ->check(CLI::IsMember({"path", "cache-path", "ir"}))
        ->capture_default_str();
    addCommonOptions(*cmd, o->common);
    addCacheOptions(*cmd, o->cache);
#ifdef VISCACHE_HAVE_VIEWER
    view::ViewerOptions& v = o->viewer;
    cmd->add_option("--script", v.script,
                    "Run the actions of this file in the window, then exit (docs/viewer.md)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--log", v.log,
                    "With --script: write the UI's frame times and move latencies "
                    "here as JSON");
    cmd->add_option("--cache", v.cacheFile, "Start from this saved cache");
    cmd->add_option("--seed", v.seed, "Random seed");
    cmd->add_option("--out-prefix", v.outPrefix,
                    "Images, caches and camera paths saved from the panel are named from this")
        ->capture_default_str();
#endif
    cmd->callback([o, &exitCode] { exitCode = runView(*o); });
}

}  // namespace viscache::cli
