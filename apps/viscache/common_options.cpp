#include <tbb/global_control.h>

#include <optional>
#include <string>

#include "commands.h"
#include "viscache/render/path_tracer.h"
#include "viscache/util/log.h"

namespace viscache::cli {

void addCommonOptions(CLI::App& cmd, CommonOptions& options, bool withSubdivide) {
    cmd.add_flag("--quiet,-q", options.quiet, "No progress or information output");
    cmd.add_flag("--ignore-missing", options.ignoreMissing,
                 "Warn about absent referenced files instead of failing: missing meshes are "
                 "skipped, missing textures become constants");
    cmd.add_option("--threads", options.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(0, 4096));
    if (!withSubdivide) return;
    cmd.add_option("--subdivide", options.subdivide,
                   "Split every triangle into 4^K by its edge midpoints (the same surfaces, "
                   "more triangles)")
        ->check(CLI::Range(0, 15));
}

std::optional<int> parseSplitCount(const std::string& value) {
    if (value == "auto") return PathTracerSettings::kAutoSplit;
    const std::optional<int> count =
        parseWhole<int>(value, [](const std::string& s, size_t* used) { return std::stoi(s, used); });
    if (!count || *count < 1 || *count > 64) return std::nullopt;
    return count;
}

void addSplitOption(CLI::App& cmd, int& split, const std::string& description) {
    const auto parse = [](std::string& value) -> std::string {
        const std::optional<int> count = parseSplitCount(value);
        if (!count) return "expected auto or a count from 1 to 64, got " + value;
        value = std::to_string(*count);
        return {};
    };
    cmd.add_option("--split", split, description)
        ->transform(CLI::Validator(parse, "auto|1..64", "split"));
}

std::shared_ptr<void> applyCommonOptions(const CommonOptions& options) {
    setQuiet(options.quiet);
    if (options.threads <= 0) return nullptr;
    return std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 size_t(options.threads));
}

}  // namespace viscache::cli
