// `viscache diff A B`: error metrics of image A against reference B.
#include <algorithm>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "viscache/analysis/image_metrics.h"
#include "viscache/scene/image.h"

namespace viscache::cli {

namespace {

struct DiffOptions {
    std::string image, reference;
    bool json = false;
    float clampAt = 0.0f;
    int blocks = 0;
};

/// 8-bit formats hold sRGB-encoded values; float formats are linear.
bool isDisplayEncoded(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tga" || ext == ".bmp";
}

nlohmann::json colorJson(Color c) { return {c.r, c.g, c.b}; }

int runDiff(const DiffOptions& o) {
    Image a = loadImage(o.image, isDisplayEncoded(o.image));
    Image b = loadImage(o.reference, isDisplayEncoded(o.reference));
    ImageErrors e = compareImages(a, b, o.clampAt);
    std::optional<ImageErrors> blocks;
    if (o.blocks > 0) blocks = compareBlockMeans(a, b, o.blocks);
    if (o.json) {
        nlohmann::json j = {{"image", o.image},
                            {"reference", o.reference},
                            {"relmse", e.relMse},
                            {"rmse", e.rmse},
                            {"mean_image", colorJson(e.meanImage)},
                            {"mean_reference", colorJson(e.meanReference)},
                            {"non_finite_pixels", e.nonFinite},
                            {"clamp", o.clampAt}};
        if (blocks) {
            j["blocks"] = o.blocks;
            j["relmse_blocks"] = blocks->relMse;
        }
        fmt::print("{}\n", j.dump(2));
    } else {
        fmt::print("relMSE  {:.6g}\nRMSE    {:.6g}\n", e.relMse, e.rmse);
        if (blocks) fmt::print("relMSE of {}x{} block means  {:.6g}\n", o.blocks, o.blocks, blocks->relMse);
        for (int k = 0; k < 3; ++k)
            fmt::print("mean {}  {:.6g} vs {:.6g} ({:+.2f}%)\n", "RGB"[k], e.meanImage[k],
                       e.meanReference[k],
                       e.meanReference[k] != 0
                           ? 100.0 * (e.meanImage[k] / e.meanReference[k] - 1.0)
                           : 0.0);
        if (e.nonFinite) fmt::print("non-finite pixels {}\n", e.nonFinite);
    }
    return 0;
}

}  // namespace

void addDiffCommand(CLI::App& app, int& exitCode) {
    auto o = std::make_shared<DiffOptions>();
    CLI::App* cmd = app.add_subcommand(
        "diff", "Compare an image with a reference: relMSE, RMSE and channel means (the larger "
                "image is box-filtered down by an integer factor)");
    cmd->add_option("image", o->image, "Image to evaluate")->required()->check(CLI::ExistingFile);
    cmd->add_option("reference", o->reference, "Reference image")->required()->check(CLI::ExistingFile);
    cmd->add_flag("--json", o->json, "Print the metrics as JSON");
    cmd->add_option("--clamp", o->clampAt, "Clamp both images to [0, V] first (0: no clamping)")
        ->check(CLI::Range(0.0f, 1e30f));
    cmd->add_option("--blocks", o->blocks,
                    "Also the relMSE of N x N block means (images cropped to whole blocks): "
                    "noise falls by N^2, bias stays")
        ->check(CLI::Range(1, 4096));
    cmd->callback([o, &exitCode] { exitCode = runDiff(*o); });
}

}  // namespace viscache::cli
