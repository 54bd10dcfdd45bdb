// `viscache render`: progressive rendering of a scene to EXR + PNG.
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "interrupt.h"
#include "scene_options.h"
#include "viscache/accel/embree_scene.h"
#include "viscache/render/film.h"
#include "viscache/render/path_tracer.h"
#include "viscache/render/progressive.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

namespace viscache::cli {

namespace {

struct RenderOptions {
    std::string scene;
    std::string integrator = "path";
    int spp = 0;
    double time = 0;
    std::string res;
    int maxDepth = -1;
    uint64_t seed = 0;
    std::string out = "viscache.exr";
    std::string stats;
    CommonOptions common;
};

/// The EXR and PNG paths for --out (whichever it names, the other goes beside it).
std::pair<std::string, std::string> outputPaths(const std::string& out) {
    std::filesystem::path p(out);
    std::string ext = p.extension().string();
    if (ext == ".exr") return {out, p.replace_extension(".png").string()};
    if (ext == ".png") return {std::filesystem::path(out).replace_extension(".exr").string(), out};
    throw Error("--out " + out + ": expected a file name ending in .exr or .png");
}

int runRender(const RenderOptions& o) {
    auto threads = applyCommonOptions(o.common);
    if (o.integrator != "path")
        throw Error("--integrator " + o.integrator + ": unknown integrator (available: path)");
    auto [exrPath, pngPath] = outputPaths(o.out);

    auto setup = openScene(o.scene, o.common, o.res);
    const Scene& scene = setup->scene;
    const PerspectiveCamera& camera = *setup->camera;
    const int width = camera.width(), height = camera.height();
    PathTracerSettings settings;
    settings.maxDepth = o.maxDepth >= 0 ? o.maxDepth : scene.maxDepth;
    PathTracer integrator(*setup->accel, camera, settings);

    ProgressiveSettings progressive;
    progressive.maxPasses = o.spp > 0 ? o.spp : (o.time > 0 ? 0 : scene.pixelSamples);
    progressive.timeLimit = o.time;
    progressive.seed = o.seed;
    info("{}: {} triangles, {} lights, {}x{}, max depth {}, {}", scene.source,
         scene.triangleCount(), scene.lights.size(), width, height, settings.maxDepth,
         o.time > 0 ? fmt::format("{} s", o.time) : fmt::format("{} spp", progressive.maxPasses));

    const std::atomic<bool>& stop = installInterruptHandlers();
    Film film(width, height);
    RenderStats stats = renderProgressive(integrator, film, progressive, &stop);

    ImageMetadata meta = {
        {"viscache:integrator", integrator.name()},
        {"viscache:scene", scene.source},
        {"viscache:spp", std::to_string(stats.passes)},
        {"viscache:render_time_s", fmt::format("{:.3f}", stats.seconds)},
        {"viscache:seed", std::to_string(o.seed)},
        {"viscache:max_depth", std::to_string(settings.maxDepth)},
        {"viscache:interrupted", stats.interrupted ? "true" : "false"},
    };
    Image image = film.toImage();
    writeImage(image, exrPath, meta);
    writeImage(image, pngPath);
    if (stats.nonFinite > 0)
        warn("{} samples were NaN or infinite and were discarded", stats.nonFinite);
    info("wrote {} and {}: {} spp in {:.2f} s ({:.2f} Msamples/s)", exrPath, pngPath,
         stats.passes, stats.seconds,
         stats.seconds > 0 ? double(stats.passes) * width * height / stats.seconds * 1e-6 : 0.0);

    if (!o.stats.empty()) {
        nlohmann::json j = {
            {"scene", scene.source},
            {"integrator", integrator.name()},
            {"width", width},
            {"height", height},
            {"spp", stats.passes},
            {"render_s", stats.seconds},
            {"load_s", setup->loadSeconds},
            {"bvh_build_s", setup->buildSeconds},
            {"triangles", scene.triangleCount()},
            {"lights", scene.lights.size()},
            {"max_depth", settings.maxDepth},
            {"seed", o.seed},
            {"non_finite_samples", stats.nonFinite},
            {"interrupted", stats.interrupted},
            {"msamples_per_s",
             stats.seconds > 0 ? double(stats.passes) * width * height / stats.seconds * 1e-6 : 0.0},
            {"warnings", warningCount()},
            {"output", exrPath},
        };
        std::ofstream f(o.stats);
        if (!(f << j.dump(2) << "\n")) throw Error(o.stats + ": cannot write the statistics file");
    }
    if (stats.interrupted) {
        info("render interrupted after {} passes; the image so far was saved", stats.passes);
        return kInterruptedExitCode;
    }
    return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Render a scene (default: the built-in Cornell box)");
    cmd->add_option("scene", o->scene, "pbrt-v3 scene or mesh file (OBJ, PLY, glTF)");
    cmd->add_option("--integrator", o->integrator, "Integrator: path")->capture_default_str();
    auto* spp = cmd->add_option("--spp", o->spp, "Samples per pixel (default: the scene's)")
                    ->check(CLI::Range(1, 1 << 24));
    cmd->add_option("--time", o->time, "Render for this many seconds instead of a sample count")
        ->check(CLI::Range(1e-3, 1e7))
        ->excludes(spp);
    cmd->add_option("--res", o->res, "Image size WxH (keeps the field of view)");
    cmd->add_option("--max-depth", o->maxDepth, "Maximum number of bounces (default: the scene's)")
        ->check(CLI::Range(0, 100000));
    cmd->add_option("--seed", o->seed, "Random seed: the same seed gives the same image");
    cmd->add_option("--out,-o", o->out, "Output image (.exr; a .png is written beside it)")
        ->capture_default_str();
    cmd->add_option("--stats", o->stats, "Write render statistics as JSON to this file");
    addCommonOptions(*cmd, o->common);
    cmd->callback([o, &exitCode] { exitCode = runRender(*o); });
}

}  // namespace viscache::cli
