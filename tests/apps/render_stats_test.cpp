// `viscache render --stats`: a cache-path render reports the cache settings it rendered with,
// under the names of the options that set them.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/process.h"
#include "support/temp_files.h"

namespace viscache::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json renderStats(const fs::path& dir, const std::vector<std::string>& options) {
    std::vector<std::string> args = {viscacheBinary(), "render", "--spp", "1", "--res", "16x16",
                                     "--threads", "1", "--quiet", "--out",
                                     (dir / "image.exr").string(), "--stats",
                                     (dir / "stats.json").string()};
    args.insert(args.end(), options.begin(), options.end());
    const ProcessResult r = runProcess(args, dir / "stderr.txt");
    EXPECT_FALSE(r.timedOut);
    EXPECT_EQ(r.exitCode, 0) << r.stderrText;
    std::ifstream in(dir / "stats.json");
    return nlohmann::json::parse(in);
}

TEST(RenderStats, CachePathReportsTheCacheSettingsItRenderedWith) {
    const fs::path dir = freshTempDirForCurrentTest();
    // None of them the default.
    const nlohmann::json stats = renderStats(
        dir, {"--integrator", "cache-path", "--records", "64", "--map-res", "32",
              "--cache-from-bounce", "1", "--lookup", "snap-paper", "--checked-bounces", "2",
              "--gap-scale", "0.5", "--cache-shadow-rays", "off"});
    EXPECT_EQ(stats.at("cache_from_bounce").get<int>(), 1);
    EXPECT_EQ(stats.at("lookup").get<std::string>(), "snap-paper");
    EXPECT_EQ(stats.at("checked_bounces").get<int>(), 2);
    EXPECT_EQ(stats.at("gap_scale").get<float>(), 0.5f);
    EXPECT_EQ(stats.at("cache_shadow_rays").get<std::string>(), "off");
}

TEST(RenderStats, PathHasNoCacheSettings) {
    const fs::path dir = freshTempDirForCurrentTest();
    const nlohmann::json stats = renderStats(dir, {"--integrator", "path"});
    EXPECT_FALSE(stats.contains("gap_scale"));
    EXPECT_FALSE(stats.contains("lookup"));
}

}  // namespace
}  // namespace viscache::test
