// `viscache bench scaling`: `bench throughput` and `bench ir` at each `--subdivide` level of a
// scene (issue 16: does the cache's cost stay put while the BVH's grows?). Each level runs
// in processes of its own, this program run again: a level's peak memory is its own (the
// child's rusage), and the memory of one level is returned before the next is built.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "json_report.h"
#include "viscache/util/error.h"
#include "viscache/util/log.h"

extern char** environ;

namespace viscache::cli {

namespace {

struct BenchScalingOptions {
    std::string scene;
    std::string json;
    std::vector<int> levels = {0, 1, 2, 3};
    std::string records = "4000";
    int vpls = 500;
    std::string vertices = "1048576";    // bench throughput's workload
    std::string res = "160x90";          // bench ir's image ...
    std::string frames = "4";            // ... its frames per mode ...
    std::string referenceFrames = "32";  // ... and its reference's
    CommonOptions common;
};

/// Runs this program with `args`; returns its exit status and its peak resident bytes.
int runSelf(const std::vector<std::string>& args, long* peakBytes) {
    std::vector<std::string> all = {"viscache"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0)
        throw Error("bench scaling: could not run viscache again (/proc/self/exe)");
    int status = 0;
    struct rusage usage {};
    if (wait4(pid, &status, 0, &usage) != pid) throw Error("bench scaling: lost a child run");
    *peakBytes = usage.ru_maxrss * 1024L;  // Linux reports kilobytes
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

nlohmann::json readJson(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(fmt::format("bench scaling: {} was not written", path));
    return nlohmann::json::parse(in);
}

int runBenchScaling(const BenchScalingOptions& o) {
    setQuiet(o.common.quiet);  // the children run with their own --threads
    const std::string dir =
        (std::filesystem::temp_directory_path() / fmt::format("viscache-scaling-{}", getpid()))
            .string();
    std::filesystem::create_directories(dir);
    // The children's reports go when this run ends, by an error too.
    struct RemoveOnExit {
        std::string path;
        ~RemoveOnExit() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    } removeDir{dir};
    nlohmann::json out = nlohmann::json::array();
    for (int k : o.levels) {
        std::vector<std::string> common = {"--subdivide", std::to_string(k), "--quiet"};
        if (!o.scene.empty()) common.insert(common.begin(), o.scene);
        if (o.common.ignoreMissing) common.push_back("--ignore-missing");
        if (o.common.threads > 0) {
            common.push_back("--threads");
            common.push_back(std::to_string(o.common.threads));
        }
        auto with = [&](std::vector<std::string> head, std::vector<std::string> tail) {
            head.insert(head.end(), common.begin(), common.end());
            head.insert(head.end(), tail.begin(), tail.end());
            return head;
        };
        info("bench scaling: level {} (bench throughput, then bench ir)", k);
        const std::string throughputJson = fmt::format("{}/throughput-{}.json", dir, k);
        const std::string irJson = fmt::format("{}/ir-{}.json", dir, k);
        long peakThroughput = 0, peakIr = 0;
        if (runSelf(with({"bench", "throughput"}, {"--records", o.records, "--vertices", o.vertices,
                                                   "--json", throughputJson}),
                    &peakThroughput) != 0 ||
            runSelf(
                with({"bench", "ir"}, {"--records", o.records, "--vpls", std::to_string(o.vpls),
                                       "--res", o.res, "--frames", o.frames, "--reference-frames",
                                       o.referenceFrames, "--json", irJson}),
                &peakIr) != 0)
            throw Error(fmt::format("bench scaling: level {} failed (its error is above)", k));
        const nlohmann::json t = readJson(throughputJson), ir = readJson(irJson);
        nlohmann::json level = {{"subdivide", k},
                                {"peak_rss_bytes", std::max(peakThroughput, peakIr)}};
        for (const char* key :
             {"triangles", "bvh_build_s", "bvh_bytes", "embree_mrays_s", "cache_snap_mrays_s",
              "ratio_snap", "cache_snap_paper_mrays_s", "ratio_snap_paper", "lookup_ns"})
            level[key] = t.at(key);
        for (const char* key :
             {"frame_ms_exact", "frame_ms_shadowmap", "frame_ms_cache", "frame_ms_all_visible",
              "speedup_cache_vs_shadowmap", "cache_build_s"})
            level[key] = ir.at(key);
        out.push_back(level);
    }
    writeJsonReport({{"bench", "scaling"}, {"scene", o.scene}, {"levels", out}}, o.json);
    return 0;
}

}  // namespace

void addBenchScalingCommand(CLI::App& bench, int& exitCode) {
    auto o = std::make_shared<BenchScalingOptions>();
    CLI::App* cmd = bench.add_subcommand(
        "scaling", "bench throughput and bench ir at each --subdivide level of a scene");
    cmd->add_option("scene", o->scene, "Scene file (default: the built-in Cornell box)");
    cmd->add_option("--json", o->json, "Write the report here (default: standard output)");
    cmd->add_option("--subdivide", o->levels, "Comma-separated levels K (4^K triangles each)")
        ->delimiter(',')
        ->check(CLI::Range(0, 15))
        ->capture_default_str();
    cmd->add_option("--records", o->records, "Cache capacity in records")->capture_default_str();
    cmd->add_option("--vpls", o->vpls, "bench ir: light paths per frame")->capture_default_str();
    cmd->add_option("--vertices", o->vertices, "bench throughput: path vertices in the workload")
        ->capture_default_str();
    cmd->add_option("--res", o->res, "bench ir: image size WxH")->capture_default_str();
    cmd->add_option("--frames", o->frames, "bench ir: frames per mode")->capture_default_str();
    cmd->add_option("--reference-frames", o->referenceFrames, "bench ir: frames of its reference")
        ->capture_default_str();
    // Its own --subdivide is the list of levels.
    addCommonOptions(*cmd, o->common, /*withSubdivide=*/false);
    cmd->callback([o, &exitCode] { exitCode = runBenchScaling(*o); });
}

}  // namespace viscache::cli
