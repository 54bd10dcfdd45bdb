#pragma once
// Subcommands of the `viscache` program; each registers itself on the CLI11 app and stores
// its exit status in `exitCode` when it runs.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "viscache/util/error.h"

namespace viscache::cli {

/// A command-line value refused after CLI11 parsed it (--res 8by8): exit status 2, like the
/// usage errors CLI11 finds itself; errors in input files exit 1.
class UsageError : public Error {
public:
    using Error::Error;
};

void addRenderCommand(CLI::App& app, int& exitCode);
void addDiffCommand(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
/// `bench refine` and `bench visibility`, under the `bench` group.
void addBenchCacheCommands(CLI::App& bench, int& exitCode);
/// `bench ir`, under the `bench` group.
void addBenchIrCommand(CLI::App& bench, int& exitCode);
/// `bench scaling`: bench throughput and bench ir at each --subdivide level.
void addBenchScalingCommand(CLI::App& bench, int& exitCode);
/// `bench parameters`: the cache measured per record count and map resolution.
void addBenchParametersCommand(CLI::App& bench, int& exitCode);
void addCacheCommand(CLI::App& app, int& exitCode);
void addCompareCommand(CLI::App& app, int& exitCode);
/// `view`: the progressive renderer in a window (a build without the viewer says so).
void addViewCommand(CLI::App& app, int& exitCode);

/// Options every scene-taking command shares.
struct CommonOptions {
    bool quiet = false;
    bool ignoreMissing = false;
    int threads = 0;  ///< 0: all cores
    int subdivide = 0;  ///< --subdivide K: each triangle split into 4^K
};
/// Adds --quiet, --ignore-missing, --threads and (`withSubdivide`) --subdivide to `cmd`; a
/// command with a list of levels of its own leaves --subdivide out.
void addCommonOptions(CLI::App& cmd, CommonOptions& options, bool withSubdivide = true);
/// A split count as the command line gives it: "auto" (PathTracerSettings::kAutoSplit) or
/// 1 to 64; nullopt for anything else.
std::optional<int> parseSplitCount(const std::string& value);

/// `convert(text, &used)` (std::stoi, std::stof, ...) where it reads the whole of `text`;
/// nothing where it throws or stops short.
template <typename T, typename Convert>
std::optional<T> parseWhole(const std::string& text, Convert convert) {
    size_t used = 0;
    T value{};
    try {
        value = convert(text, &used);
    } catch (const std::exception&) {
        return std::nullopt;
    }
    if (used != text.size()) return std::nullopt;
    return value;
}
/// Adds --split to `cmd`: a count of continuations (1 to 64) or "auto"
/// (PathTracerSettings::kAutoSplit) into `split`, which stays 0 (the integrator's default)
/// where the option is not given.
void addSplitOption(CLI::App& cmd, int& split, const std::string& description);
/// Applies --quiet and --threads (the returned object limits oneTBB while it lives: keep it
/// for the command's whole run).
[[nodiscard]] std::shared_ptr<void> applyCommonOptions(const CommonOptions& options);

}  // namespace viscache::cli
