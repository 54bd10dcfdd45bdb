#include "view_script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "script_runner.h"
#include "view_settings.h"
#include "viscache/util/error.h"

namespace viscache::view {
namespace {

using testing::HasSubstr;
using Kind = ScriptAction::Kind;

std::string errorOf(const std::string& text) {
    try {
        parseViewScript(text, "s.txt", "/scripts");
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(ViewScript, ParsesEveryActionAndResolvesFilesAgainstTheScriptsFolder) {
    const auto actions = parseViewScript(
        "# a comment\nmove 0.1 -2 3\nturn 10 -5\norbit 30 0\nreset\nset integrator cache-path\n"
        "overlay importance\npick 100 50\nwait-passes 4\nwait-frames 2\nscreenshot shots/a.png\n"
        "save-image /abs/b.exr\nsave-cache c.vcache\nkeyframe path.txt\n\nquit\n",
        "s.txt", "/scripts");
    ASSERT_EQ(actions.size(), 14u);
    EXPECT_EQ(actions[0].kind, Kind::kMove);
    EXPECT_EQ(actions[0].numbers, (std::vector<double>{0.1, -2, 3}));
    EXPECT_EQ(actions[0].line, 2);
    EXPECT_EQ(actions[4].key, "integrator");
    EXPECT_EQ(actions[4].text, "cache-path");
    EXPECT_EQ(actions[5].text, "importance");
    EXPECT_EQ(actions[9].text, "/scripts/shots/a.png");
    EXPECT_EQ(actions[10].text, "/abs/b.exr");
    EXPECT_EQ(actions[13].kind, Kind::kQuit);
}

TEST(ViewScript, MalformedLinesNameTheFileAndLine) {
    EXPECT_THAT(errorOf("fly 1 2 3\n"), HasSubstr("s.txt:1: unknown action 'fly'"));
    EXPECT_THAT(errorOf("\nmove 1 2\n"), HasSubstr("s.txt:2: move takes 3 numbers"));
    EXPECT_THAT(errorOf("move 1 2 3 4\n"), HasSubstr("s.txt:1: unexpected '4'"));
    EXPECT_THAT(errorOf("wait-passes 1.5\n"),
                HasSubstr("s.txt:1: wait-passes takes a whole number"));
    EXPECT_THAT(errorOf("screenshot a.jpg\n"), HasSubstr("s.txt:1: screenshot a.jpg: expected"));
    EXPECT_THAT(errorOf("set integrator whitted\n"),
                HasSubstr("s.txt:1: set integrator whitted: expected one of path, cache-path, ir"));
    EXPECT_THAT(errorOf("set colour red\n"), HasSubstr("s.txt:1: set colour: unknown setting"));
    EXPECT_THAT(errorOf("set alpha 2\n"), HasSubstr("s.txt:1: set alpha 2: expected a number"));
    EXPECT_THAT(errorOf("overlay gamma\n"),
                HasSubstr("s.txt:1: overlay gamma: expected importance"));
}

TEST(ViewSettings, SetTakesEveryKeyAndTellsRenderChangesFromDisplayOnes) {
    ViewSettings s;
    const ViewSettings before = s;
    setViewSetting(s, "exposure", "1.5");
    setViewSetting(s, "tone-map", "aces");
    setViewSetting(s, "overlay", "utility");
    EXPECT_FALSE(s.rendersDifferently(before));
    EXPECT_EQ(s.toneMap, ToneMap::kAces);
    setViewSetting(s, "lookup", "march");
    EXPECT_TRUE(s.rendersDifferently(before));
    EXPECT_FALSE(s.needsNewCache(before));
    setViewSetting(s, "records", "1000");
    EXPECT_TRUE(s.needsNewCache(before));
    for (const std::string& key : viewSettingKeys()) EXPECT_FALSE(key.empty());
}

TEST(ViewSettings, EveryRenderSettingRestartsTheRenderAndNoDisplaySettingDoes) {
    const ViewSettings defaults;
    const std::pair<const char*, const char*> render[] = {
        {"integrator", "ir"}, {"bounce", "1"},    {"lookup", "oracle"},
        {"cache-shadow-rays", "off"}, {"ir-visibility", "exact"}, {"vpls", "7"},
        {"max-depth", "3"}, {"alpha", "0.25"}, {"records", "100"}, {"refine-steps", "5"}};
    for (const auto& [key, value] : render) {
        ViewSettings s;
        setViewSetting(s, key, value);
        EXPECT_TRUE(s.rendersDifferently(defaults)) << key;
    }
    const std::pair<const char*, const char*> display[] = {
        {"exposure", "2"}, {"tone-map", "reinhard"}, {"overlay", "importance"}, {"speed", "3"}};
    for (const auto& [key, value] : display) {
        ViewSettings s;
        setViewSetting(s, key, value);
        EXPECT_FALSE(s.rendersDifferently(defaults)) << key;
    }
    // Every key is one or the other.
    EXPECT_EQ(viewSettingKeys().size(), std::size(render) + std::size(display));
}

/// A viewer without a window: counts what the script asks of it.
class FakeHost : public ScriptHost {
public:
    void apply(const ScriptAction& a) override {
        applied.push_back(a.kind);
        ++m_requests;
        if (a.kind == Kind::kMove) ++m_generation;
    }
    uint64_t requestedGeneration() const override { return m_generation; }
    uint64_t requests() const override { return m_requests; }
    void requestScreenshot(const std::string& path) override {
        shots.push_back(path);
        m_shotDone = false;
    }
    bool screenshotDone() const override { return m_shotDone; }
    void drawFrame() { m_shotDone = true; }

    std::vector<Kind> applied;
    std::vector<std::string> shots;
    uint64_t m_generation = 0, m_requests = 0;
    bool m_shotDone = true;
};

TEST(ScriptRunner, WaitsForPassesRenderedAfterItsRequestsAndForScreenshots) {
    ScriptRunner runner(
        parseViewScript("overlay importance\nwait-passes 2\nscreenshot a.png\nmove 0 0 1\n",
                        "s.txt", "/d"),
        "s.txt");
    FakeHost host;
    EXPECT_TRUE(runner.step(host, 0.0));
    EXPECT_EQ(host.applied, std::vector<Kind>{Kind::kOverlay});
    // An image rendered before the overlay was asked for does not count.
    runner.imageShown(0, 0, 1, false, 0.1);
    EXPECT_TRUE(runner.step(host, 0.1));
    runner.imageShown(0, 1, 2, true, 0.15);  // a preview is no pass
    EXPECT_TRUE(runner.step(host, 0.15));
    runner.imageShown(0, 1, 3, false, 0.2);
    EXPECT_TRUE(runner.step(host, 0.2));
    EXPECT_TRUE(host.shots.empty());
    runner.imageShown(0, 1, 4, false, 0.3);
    EXPECT_TRUE(runner.step(host, 0.3));  // the screenshot is asked for, not yet drawn
    EXPECT_EQ(host.shots, std::vector<std::string>{"/d/a.png"});
    host.drawFrame();
    EXPECT_FALSE(runner.step(host, 0.4));  // the move, then the end
    EXPECT_EQ(host.applied.back(), Kind::kMove);
    runner.imageShown(1, 2, 5, true, 0.5);
    runner.imageShown(1, 2, 6, false, 0.65);
    EXPECT_THAT(runner.summary(),
                HasSubstr("slowest move to its first image 0.10 s, to its first pass 0.25 s"));
}

TEST(ScriptRunner, FailedActionsNameTheScriptLine) {
    class Failing : public FakeHost {
        void apply(const ScriptAction&) override { throw Error("cannot write x.exr"); }
    } host;
    ScriptRunner runner(parseViewScript("\n\nsave-image x.exr\n", "s.txt", "/d"), "s.txt");
    try {
        runner.step(host, 0);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("s.txt:3: cannot write x.exr"));
    }
}

}  // namespace
}  // namespace viscache::view
