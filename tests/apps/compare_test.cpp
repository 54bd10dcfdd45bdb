// `viscache compare` methods with settings of their own ("@..."): each method renders with
// its own, and the report says which.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/temp_files.h"
#include "viscache/render/cache_backend.h"
#include "viscache/render/cache_path_tracer.h"

namespace viscache::test {
namespace {

namespace fs = std::filesystem;

TEST(CompareMethods, EachCachePathMethodTakesItsOwnSettings) {
    const fs::path dir = freshTempDirForCurrentTest();
    ProcessResult r =
        runProcess({viscacheBinary(), "compare", "--integrators",
                    "cache-path-b1@gap=0@checked=0@shadows=on,cache-path-b1@3", "--records", "64",
                    "--time", "0.5", "--res", "16x16", "--threads", "1", "--quiet", "--out-dir",
                    (dir / "cmp").string(), "--json", (dir / "cmp.json").string()},
                   dir / "stderr.txt");
    ASSERT_FALSE(r.timedOut);
    ASSERT_EQ(r.exitCode, 0) << r.stderrText;
    std::ifstream in(dir / "cmp.json");
    const nlohmann::json results = nlohmann::json::parse(in).at("results");

    const nlohmann::json& own = results.at("cache-path-b1@gap=0@checked=0@shadows=on");
    EXPECT_EQ(own.at("gap_scale").get<float>(), 0.0f);
    EXPECT_EQ(own.at("checked_bounces").get<int>(), 0);
    EXPECT_EQ(own.at("cache_shadow_rays").get<std::string>(), "on");
    EXPECT_EQ(own.at("cache_from_bounce").get<int>(), 1);
    EXPECT_EQ(own.at("lookup").get<std::string>(), "snap");
    // Only the settings it names change: its split count is cache-path's default.
    constexpr int kDefault = CachePathTracer::kDefaultSplitCount;
    EXPECT_EQ(own.at("split"), kDefault == PathTracerSettings::kAutoSplit
                                   ? nlohmann::json("auto")
                                   : nlohmann::json(kDefault));

    const CacheBackendSettings defaults;
    const nlohmann::json& split = results.at("cache-path-b1@3");
    EXPECT_EQ(split.at("gap_scale").get<float>(), defaults.gapScale);
    EXPECT_EQ(split.at("checked_bounces").get<int>(), defaults.checkedBounces);
    EXPECT_EQ(split.at("cache_shadow_rays").get<std::string>(), "unchecked");
    EXPECT_EQ(split.at("split").get<int>(), 3);
    EXPECT_TRUE(fs::exists(dir / "cmp" / "cache-path-b1@3.exr"));
}

}  // namespace
}  // namespace viscache::test
