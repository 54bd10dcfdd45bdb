// Signals sent to the real `viscache` program: the first SIGINT/SIGTERM stops the work after
// the current pass (or refinement step) and saves what was done, with its sample count, and
// exits with 128 + the signal; a second signal exits at once.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>

#include "support/process.h"
#include "support/temp_files.h"
#include "viscache/cache/persistence.h"
#include "viscache/render/film.h"

namespace viscache::test {
namespace {

namespace fs = std::filesystem;

// The render line (after the scene loaded, before the first pass): from then on the
// handlers are in place and passes are running.
constexpr const char* kRendering = " triangles, ";
constexpr double kLimit = 30.0;  // a hang, not a slow machine

/// Starts `viscache args...` with stderr in `dir`/stderr.txt.
std::unique_ptr<ChildProcess> start(const fs::path& dir, std::vector<std::string> args) {
    args.insert(args.begin(), viscacheBinary());
    return std::make_unique<ChildProcess>(args, dir / "stderr.txt");
}

/// Waits until stderr shows `line`, lets the work run a moment, sends `sig` and expects the
/// program to exit by itself (no crash, no hang) with `exitCode`.
void expectStopsWith(ChildProcess& child, const char* line, int sig, int exitCode) {
    ASSERT_TRUE(child.waitForStderr(line, kLimit)) << child.stderrText();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    child.signal(sig);
    ProcessResult r = child.wait(kLimit);
    ASSERT_FALSE(r.timedOut);
    ASSERT_EQ(r.signal, 0);
    EXPECT_EQ(r.exitCode, exitCode) << r.stderrText;
    if (sig == SIGTERM || sig == SIGINT) {
        EXPECT_NE(r.stderrText.find("interrupted"), std::string::npos) << r.stderrText;
    }
}

void expectSavedImage(const fs::path& exr, const std::string& integrator) {
    ASSERT_TRUE(fs::exists(exr));
    EXPECT_TRUE(fs::exists(fs::path(exr).replace_extension(".png")));
    ImageMetadata meta = readImageMetadata(exr.string());
    EXPECT_EQ(meta["viscache:interrupted"], "true");
    EXPECT_EQ(meta["viscache:integrator"], integrator);
    // At least one pass was done and the file says how many samples it holds.
    const int spp = std::stoi(meta["viscache:spp"]);
    EXPECT_GE(spp, 1);
    EXPECT_LT(spp, 1000000);
    EXPECT_EQ(meta["viscache:passes"], meta["viscache:spp"]);
}

TEST(Interrupt, SigtermSavesTheImageWithItsSampleCountAndExits143) {
    const fs::path dir = freshTempDirForCurrentTest();
    auto child = start(dir, {"render", "--spp", "1000000", "--res", "32x32", "--threads", "1",
                             "--out", (dir / "t.exr").string()});
    expectStopsWith(*child, kRendering, SIGTERM, 143);
    expectSavedImage(dir / "t.exr", "path");
}

TEST(Interrupt, SigintStopsACachePathRender) {
    const fs::path dir = freshTempDirForCurrentTest();
    auto child = start(dir, {"render", "--integrator", "cache-path", "--records", "50", "--map-res",
                             "8", "--refine-steps", "1", "--spp", "1000000", "--res", "16x16",
                             "--threads", "1", "--out", (dir / "c.exr").string()});
    expectStopsWith(*child, "cache: ", SIGINT, 130);
    expectSavedImage(dir / "c.exr", "cache-path");
}

// compare holds every method's film while they take turns: a stop saves all of them.
TEST(Interrupt, SigintDuringCompareSavesEveryMethodsImage) {
    const fs::path dir = freshTempDirForCurrentTest();
    auto child = start(
        dir, {"compare", "--integrators", "path,cache-path-b1,ir:cache", "--records", "50",
              "--map-res", "8", "--vpls", "8", "--time", "1000", "--res", "16x16", "--threads", "1",
              "--out-dir", (dir / "cmp").string(), "--json", (dir / "cmp.json").string()});
    expectStopsWith(*child, "methods set up", SIGINT, 130);
    for (const char* name : {"path", "cache-path-b1", "ir-cache"})
        expectSavedImage(dir / "cmp" / (std::string(name) + ".exr"), name);
    EXPECT_TRUE(fs::exists(dir / "cmp" / "compare.png"));
}

TEST(Interrupt, SecondSignalExitsAtOnceWithoutWaitingForThePass) {
    const fs::path dir = freshTempDirForCurrentTest();
    // One pass of 2048 x 2048 pixels on one thread takes seconds: the first signal waits for
    // it to end, the second must not.
    auto child = start(dir, {"render", "--spp", "1000000", "--res", "2048x2048", "--threads", "1",
                             "--out", (dir / "big.exr").string()});
    ASSERT_TRUE(child->waitForStderr(kRendering, kLimit)) << child->stderrText();
    child->signal(SIGINT);
    ASSERT_TRUE(child->waitForStderr("interrupted: ", kLimit)) << child->stderrText();
    child->signal(SIGINT);
    ProcessResult r = child->wait(kLimit);
    ASSERT_FALSE(r.timedOut);
    ASSERT_EQ(r.signal, 0);
    EXPECT_EQ(r.exitCode, 130) << r.stderrText;
    // It left before the pass ended, so before anything was written.
    EXPECT_FALSE(fs::exists(dir / "big.exr"));
}

TEST(Interrupt, SigtermDuringCacheRefinementSavesTheCacheSoFar) {
    const fs::path dir = freshTempDirForCurrentTest();
    const fs::path out = dir / "c.vcache";
    auto child = start(dir, {"cache", "build", "--records", "100", "--map-res", "8", "--steps",
                             "10000000", "--threads", "1", "--out", out.string()});
    expectStopsWith(*child, "built ", SIGTERM, 143);
    // A whole, valid cache file (every checksum verified), not a partial one.
    CacheFileSummary s = readCacheSummary(out.string());
    EXPECT_GT(s.records(), 0u);
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

}  // namespace
}  // namespace viscache::test
