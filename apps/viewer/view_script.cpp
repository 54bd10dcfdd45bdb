#include "view_script.h"

#include <filesystem>
#include <map>
#include <sstream>

#include "view_settings.h"
#include "viscache/util/error.h"
#include "viscache/util/text_file.h"

namespace viscache::view {

namespace {

using Kind = ScriptAction::Kind;

/// What a command is and what it takes.
struct Syntax {
    Kind kind;
    int numbers;  ///< how many numbers follow
    enum { kNone, kFile, kSetting, kOverlay } word = kNone;
};

const std::map<std::string, Syntax>& commands() {
    static const std::map<std::string, Syntax> table = {
        {"move", {Kind::kMove, 3}},
        {"turn", {Kind::kTurn, 2}},
        {"orbit", {Kind::kOrbit, 2}},
        {"reset", {Kind::kReset, 0}},
        {"set", {Kind::kSet, 0, Syntax::kSetting}},
        {"overlay", {Kind::kOverlay, 0, Syntax::kOverlay}},
        {"pick", {Kind::kPick, 2}},
        {"wait-passes", {Kind::kWaitPasses, 1}},
        {"wait-frames", {Kind::kWaitFrames, 1}},
        {"screenshot", {Kind::kScreenshot, 0, Syntax::kFile}},
        {"save-image", {Kind::kSaveImage, 0, Syntax::kFile}},
        {"save-cache", {Kind::kSaveCache, 0, Syntax::kFile}},
        {"keyframe", {Kind::kKeyframe, 0, Syntax::kFile}},
        {"quit", {Kind::kQuit, 0}},
    };
    return table;
}

std::string commandList() {
    std::string list;
    for (const auto& [name, _] : commands()) list += (list.empty() ? "" : ", ") + name;
    return list;
}

}  // namespace

std::vector<ScriptAction> parseViewScript(const std::string& text, const std::string& name,
                                          const std::string& baseDir) {
    std::vector<ScriptAction> actions;
    std::istringstream lines(text);
    std::string line;
    for (int lineNo = 1; std::getline(lines, line); ++lineNo) {
        if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream in(line);
        std::string command;
        if (!(in >> command)) continue;  // blank line
        const SourceLocation where{name, lineNo, 0};
        auto it = commands().find(command);
        if (it == commands().end())
            throw Error(where,
                        "unknown action '" + command + "' (available: " + commandList() + ")");
        const Syntax& syntax = it->second;
        ScriptAction a{syntax.kind, {}, {}, {}, lineNo};
        for (int i = 0; i < syntax.numbers; ++i) {
            double v;
            if (!(in >> v))
                throw Error(where, command + " takes " + std::to_string(syntax.numbers) +
                                       " number" + (syntax.numbers > 1 ? "s" : ""));
            a.numbers.push_back(v);
        }
        if ((a.kind == Kind::kWaitPasses || a.kind == Kind::kWaitFrames) &&
            !(a.numbers[0] >= 0 && a.numbers[0] <= 1e6 && a.numbers[0] == int(a.numbers[0])))
            throw Error(where, command + " takes a whole number from 0 to 1000000");
        try {
            switch (syntax.word) {
                case Syntax::kNone:
                    break;
                case Syntax::kFile:
                    if (!(in >> a.text)) throw Error(command + " takes a file name");
                    if (a.kind == Kind::kScreenshot &&
                        std::filesystem::path(a.text).extension() != ".png")
                        throw Error("screenshot " + a.text +
                                    ": expected a file name ending in .png");
                    if (a.kind == Kind::kSaveImage &&
                        std::filesystem::path(a.text).extension() != ".exr")
                        throw Error("save-image " + a.text +
                                    ": expected a file name ending in .exr");
                    if (std::filesystem::path(a.text).is_relative())
                        a.text = (std::filesystem::path(baseDir) / a.text).string();
                    break;
                case Syntax::kSetting: {
                    if (!(in >> a.key >> a.text)) throw Error("set takes a KEY and a VALUE");
                    ViewSettings check;  // refuses a bad key or value here, not mid-run
                    setViewSetting(check, a.key, a.text);
                    break;
                }
                case Syntax::kOverlay:
                    if (!(in >> a.text)) throw Error("overlay takes importance, utility or off");
                    parseOverlay(a.text);
                    break;
            }
        } catch (const Error& e) {
            throw Error(where, e.what());
        }
        std::string extra;
        if (in >> extra) throw Error(where, "unexpected '" + extra + "' after " + command);
        actions.push_back(std::move(a));
    }
    return actions;
}

std::vector<ScriptAction> loadViewScript(const std::string& path) {
    const std::string text = readTextFile(path, "viewer script");
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    return parseViewScript(text, path, dir.empty() ? "." : dir.string());
}

}  // namespace viscache::view
