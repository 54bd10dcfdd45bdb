// `viscache compare`: integrators (path, cache-path from bounce 1 and 2, ir with each
// visibility mode) at equal wall time.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "cache_options.h"
#include "commands.h"
#include "interrupt.h"
#include "ir_options.h"
#include "json_report.h"
#include "scene_options.h"
#include "viscache/analysis/image_metrics.h"
#include "viscache/render/cache_path_tracer.h"
#include "viscache/render/integrator_factory.h"
#include "viscache/render/film.h"
#include "viscache/render/progressive.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"
#include "viscache/util/memory.h"
#include "viscache/util/progress.h"
#include "viscache/util/threads.h"

namespace viscache::cli {

namespace {

struct CompareOptions {
    std::string scene;
    double time = 30.0;
    std::string filter;
    FilterSampling filterSampling = FilterSampling::kSplat;
    std::string sampler;  ///< --sampler (empty: the scene's)
    std::string res;
    std::string reference;
    std::string outDir = "compare";
    std::string json;
    int maxDepth = -1;
    int split = 0;  ///< --split N or auto (kAutoSplit); 0: each method's default
    uint64_t seed = 0;
    std::string integrators = "path,cache-path-b1,cache-path-b2";
    CacheOptions cache;
    IrOptions ir;
    CommonOptions common;
};

/// One method of the comparison: its name and what sets it apart (the integrator, the
/// cache-path bounce and lookup, ir's visibility); the rest is the command's options.
struct Run {
    std::string name;  // output file stem and JSON key
    IntegratorSettings method;
    int split = 0;  // "@N" / "@auto" after the method: its own split count (0: --split's)
};

/// One "@..." of method entry `entry` applied to its run `r`: "@N" or "@auto", its own
/// split count, or "@key=value" for a cache-path method's cache settings, as `render` takes
/// them: gap (--gap-scale), checked (--checked-bounces) and shadows (--cache-shadow-rays).
/// So that settings meet at equal time in one process.
void applyMethodSetting(const std::string& entry, const std::string& setting, Run* r) {
    const size_t equals = setting.find('=');
    if (equals == std::string::npos) {
        const std::optional<int> split = parseSplitCount(setting);
        if (!split || r->method.kind == IntegratorKind::kInstantRadiosity)
            throw UsageError("--integrators: " + entry +
                             ": a path or cache-path method's split count is @auto or "
                             "@1 to @64");
        r->split = *split;
        return;
    }
    const std::string key = setting.substr(0, equals), value = setting.substr(equals + 1);
    if (r->method.kind != IntegratorKind::kCachePath)
        throw UsageError("--integrators: " + entry + ": @" + key +
                         "= is a cache-path method's setting");
    CacheBackendSettings& backend = r->method.backend;
    const std::optional<float> parsed = parseWhole<float>(
        value, [](const std::string& s, size_t* used) { return std::stof(s, used); });
    const float number = parsed ? *parsed : std::nanf("");  // NaN fails every range below
    const std::optional<CachedShadows> shadows = parseCachedShadows(value);
    if (key == "gap" && number >= 0.0f && number <= 1000.0f) {
        backend.gapScale = number;
    } else if (key == "checked" && number >= 0.0f && number <= 100000.0f &&
               number == std::floor(number)) {
        backend.checkedBounces = int(number);
    } else if (key == "shadows" && shadows) {
        backend.shadows = *shadows;
    } else {
        throw UsageError("--integrators: " + entry + ": @" + setting +
                         ": expected @gap=F (0 to 1000), @checked=N (0 to 100000) or "
                         "@shadows=unchecked|on|off");
    }
}

/// Parses "path,cache-path-b1,cache-path-b2,ir:exact,ir:shadowmap,ir:cache"; a cache-path
/// method with "-paper" snaps as the paper does (LookupMode::kSnapPaper). A method may end in
/// settings of its own, each after an "@" (applyMethodSetting): "cache-path-b2@2,
/// cache-path-b2@auto" compares two split counts, "cache-path-b1@gap=1,cache-path-b1" two
/// gap factors.
std::vector<Run> parseIntegrators(const std::string& list) {
    std::vector<Run> runs;
    std::stringstream in(list);
    std::string entry;
    while (std::getline(in, entry, ',')) {
        if (entry.empty()) continue;
        Run r;
        r.name = entry;
        const size_t at = entry.find('@');
        const std::string item = entry.substr(0, at);
        if (item == "path") {
        } else if (item == "cache-path-b1" || item == "cache-path-b2") {
            r.method.kind = IntegratorKind::kCachePath;
            r.method.backend.fromBounce = item.back() - '0';
        } else if (item == "cache-path-b1-paper" || item == "cache-path-b2-paper") {
            r.method.kind = IntegratorKind::kCachePath;
            r.method.backend.fromBounce = item[std::string("cache-path-b").size()] - '0';
            r.method.backend.lookup = LookupMode::kSnapPaper;
        } else if (item.rfind("ir:", 0) == 0 && parseVplVisibility(item.substr(3))) {
            r.method.kind = IntegratorKind::kInstantRadiosity;
            r.method.ir.visibility = *parseVplVisibility(item.substr(3));
            r.name = "ir-" + item.substr(3);
        } else {
            throw UsageError("--integrators: unknown method " + item +
                             " (available: path, cache-path-b1, cache-path-b2, "
                             "cache-path-b1-paper, cache-path-b2-paper, ir:exact, "
                             "ir:shadowmap, ir:cache)");
        }
        for (size_t from = at; from != std::string::npos;) {
            const size_t next = entry.find('@', from + 1);
            applyMethodSetting(entry, entry.substr(from + 1, next - from - 1), &r);
            from = next;
        }
        runs.push_back(r);
    }
    if (runs.empty()) throw Error("--integrators: no method given");
    return runs;
}

/// A method's integrator and film, kept for the whole comparison.
struct Method {
    Run run;
    std::unique_ptr<VisibilityCache> cache;
    std::unique_ptr<Integrator> integrator;
    std::unique_ptr<Film> film;
    double setupSeconds = 0;     // cache build and integrator construction
    double renderSeconds = 0;    // passes so far
    double lastPassSeconds = 0;  // predicts the next pass
    int passes = 0;
};

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A false-colour-free error view: |a - b| / (b + 0.1), shown as grey (clamped at 1).
Image errorImage(const Image& a, const Image& reference) {
    Image out = a;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        float e = 0.0f;
        for (int k = 0; k < 3; ++k)
            e += std::abs(a.pixels[i][k] - reference.pixels[i][k]) / (reference.pixels[i][k] + 0.1f);
        out.pixels[i] = Color(std::min(1.0f, e / 3.0f));
    }
    return out;
}

/// Images side by side (all the same size), in one row, or two rows when `below` is given.
Image sideBySide(const std::vector<Image>& top, const std::vector<Image>& below) {
    Image out;
    const int w = top[0].width, h = top[0].height;
    out.width = w * int(top.size());
    out.height = below.empty() ? h : 2 * h;
    out.pixels.assign(size_t(out.width) * out.height, Color());
    for (size_t i = 0; i < top.size(); ++i)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                out.at(int(i) * w + x, y) = top[i].at(x, y);
                if (!below.empty()) out.at(int(i) * w + x, h + y) = below[i].at(x, y);
            }
    return out;
}

int runCompare(const CompareOptions& o) {
    auto threads = applyCommonOptions(o.common);
    // A mistyped method is a usage error before any work or output directory.
    const std::vector<Run> runs = parseIntegrators(o.integrators);
    auto setup = openScene(o.scene, o.common, o.res);
    const PerspectiveCamera& camera = *setup->camera;
    const PixelFilter filter = pixelFilterFor(setup->scene, o.filter);
    std::filesystem::create_directories(o.outDir);
    std::optional<Image> reference;
    if (!o.reference.empty()) reference = loadImage(o.reference, false);
    const std::atomic<bool>& stop = installInterruptHandlers();

    PathTracerSettings pathSettings;
    pathSettings.maxDepth = o.maxDepth >= 0 ? o.maxDepth : setup->scene.maxDepth;
    pathSettings.sampleSpacing = sampleSpacingFor(0);  // equal time: the spp is not known
    pathSettings.splitCount = o.split;  // 0: each method's default
    const SamplerDesc sampler = samplerFor(setup->scene, o.sampler);

    // The methods' caches are all held at once: together they must fit, checked before
    // the first is built (each cache checks only itself).
    const CacheConfig config = cacheConfig(o.cache);
    const auto cached =
        std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.method.needsCache(); });
    if (cached > 1)
        requireMemory(double(cached) * double(config.capacity) *
                          double(VisibilityCache::bytesPerRecord(config.mapResolution)),
                      fmt::format("compare: a cache for each of its {} cached methods ({} records "
                                  "each)",
                                  cached, config.capacity));

    // Every method is set up first (its setup counts towards its time), then they render
    // in turns of one pass each until each has used its time: a change of the host's speed
    // during the comparison (other load, frequency) then slows every method alike.
    std::vector<Method> methods;
    for (const Run& run : runs) {
        Method m;
        m.run = run;
        const auto t0 = Clock::now();
        if (run.method.needsCache()) {
            m.cache = std::make_unique<VisibilityCache>(config);
            CacheRefiner(*setup->accel, *m.cache, o.seed).build(camera);
        }
        IntegratorSettings settings = run.method;
        settings.path = pathSettings;
        if (run.split != 0) settings.path.splitCount = run.split;
        settings.ir = irSettings(o.ir, pathSettings, sampler, o.cache.mapResolution, 1);
        settings.ir.visibility = run.method.ir.visibility;
        m.integrator = makeIntegrator(settings, *setup->accel, camera, m.cache.get(), o.seed);
        m.setupSeconds = secondsSince(t0);
        m.film = std::make_unique<Film>(camera.width(), camera.height(), filter, o.filterSampling);
        methods.push_back(std::move(m));
        if (stop.load()) break;
    }
    info("{} methods set up; they render in turns of one pass, {} s each", methods.size(), o.time);
    const auto renderStart = Clock::now();
    ProgressBar progress("compare", 0, o.time * double(methods.size()), !o.common.quiet);
    bool interrupted = stop.load();
    for (bool any = true; any && !interrupted;) {
        any = false;
        for (Method& m : methods) {
            // The first pass always runs, so every method has an image; a pass predicted to
            // end past the method's time is not begun.
            if (m.passes > 0 && m.setupSeconds + m.renderSeconds + m.lastPassSeconds > o.time)
                continue;
            ProgressiveSettings ps;
            ps.maxPasses = 1;
            ps.firstPass = m.passes;
            ps.seed = o.seed;
            ps.sampler = sampler;
            ps.showProgress = false;
            RenderStats stats = renderProgressive(*m.integrator, *m.film, ps, &stop);
            m.passes += stats.passes;
            m.renderSeconds += stats.seconds;
            m.lastPassSeconds = stats.seconds;
            any = true;
            if (stats.interrupted) {
                interrupted = true;
                break;
            }
        }
        double used = 0;
        int passes = 0;
        for (const Method& m : methods) {
            used += m.setupSeconds + m.renderSeconds;
            passes += m.passes;
        }
        progress.update(passes, used, double(passes) / std::max(1e-9, secondsSince(renderStart)),
                        "passes");
    }
    progress.finish();

    nlohmann::json results = nlohmann::json::object();
    std::vector<Image> images, errors;
    double pathRelMse = 0;
    for (const Method& m : methods) {
        const Run& run = m.run;
        Image image = m.film->toImage();
        writeImage(image, o.outDir + "/" + run.name + ".exr",
                   {{"viscache:integrator", run.name},
                    {"viscache:scene", setup->scene.source},
                    {"viscache:spp", std::to_string(m.film->samplesPerPixel())},
                    {"viscache:passes", std::to_string(m.passes)},
                    {"viscache:render_time_s", fmt::format("{:.3f}", m.renderSeconds)},
                    {"viscache:seed", std::to_string(o.seed)},
                    {"viscache:interrupted", interrupted ? "true" : "false"}});
        writeImage(image, o.outDir + "/" + run.name + ".png");
        nlohmann::json r = {{"spp", m.passes},
                            {"render_s", m.renderSeconds},
                            {"setup_s", m.setupSeconds},
                            {"total_s", m.setupSeconds + m.renderSeconds}};
        r.update(splitReport(*m.integrator));
        if (run.method.kind == IntegratorKind::kCachePath)
            r.update(cacheBackendReport(run.method.backend));
        if (reference) {
            ImageErrors e = compareImages(image, *reference);
            r["relmse"] = e.relMse;
            r["rmse"] = e.rmse;
            if (run.name == "path") pathRelMse = e.relMse;
            else if (pathRelMse > 0) r["relmse_ratio_to_path"] = e.relMse / pathRelMse;
            errors.push_back(errorImage(image, image.width == reference->width
                                                    ? *reference
                                                    : boxDownsample(*reference,
                                                                    reference->width / image.width)));
        }
        info("{}: {} spp in {:.2f} s (+{:.2f} s before the first pass)", run.name, m.passes,
             m.renderSeconds, m.setupSeconds);
        results[run.name] = r;
        images.push_back(std::move(image));
    }
    writeImage(sideBySide(images, errors), o.outDir + "/compare.png");
    nlohmann::json j = {{"bench", "compare"},         {"scene", setup->scene.source},
                        {"time_s", o.time},           {"width", camera.width()},
                        {"height", camera.height()},  {"threads", workerThreads()},
                        {"reference", o.reference},   {"interleaved", true},
                        {"interrupted", interrupted}, {"results", results}};
    writeJsonReport(j, o.json);
    return stop.load() ? interruptedExitCode() : 0;
}

}  // namespace

void addCompareCommand(CLI::App& app, int& exitCode) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Integrators at equal wall time (default: path and cache-path from bounce 1 and 2), "
                   "against a reference");
    cmd->add_option("scene", o->scene, "Scene file (default: the built-in Cornell box)");
    cmd->add_option("--time", o->time, "Wall time of each method in seconds (cache build included)")
        ->check(CLI::Range(0.01, 1e6))
        ->capture_default_str();
    cmd->add_option("--res", o->res, "Image size WxH");
    addFilterOption(*cmd, o->filter, o->filterSampling);
    addSamplerOption(*cmd, o->sampler);
    cmd->add_option("--reference", o->reference, "Converged image to measure relMSE against")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out-dir", o->outDir, "Folder for the images")->capture_default_str();
    cmd->add_option("--json", o->json, "Write the report here (default: standard output)");
    cmd->add_option("--max-depth", o->maxDepth, "Maximum bounces (default: the scene's)")
        ->check(CLI::Range(0, 100000));
    addSplitOption(*cmd, o->split,
                   "Continuations per path for every method (path: from bounce 2, cache-path: "
                   "from its first unchecked cached bounce), or auto: chosen as each renders "
                   "from its own variances and times (default: auto for cache-path, 1 for path)");
    cmd->add_option("--seed", o->seed, "Random seed");
    cmd->add_option("--integrators", o->integrators,
                    "Comma-separated methods: path, cache-path-b1, cache-path-b2 (-paper: the "
                    "paper's unchecked snap; @N or @auto: its own split count), ir:exact, "
                    "ir:shadowmap, ir:cache (images DIR/NAME.exr, ir as ir-exact.exr ...)")
        ->capture_default_str();
    addCacheOptions(*cmd, o->cache);
    addIrOptions(*cmd, o->ir, /*withVisibility=*/false);
    addCommonOptions(*cmd, o->common);
    cmd->callback([o, &exitCode] { exitCode = runCompare(*o); });
}

}  // namespace viscache::cli
