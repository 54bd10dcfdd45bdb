#include "script_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "viscache/util/error.h"

namespace viscache::view {

namespace {

using Kind = ScriptAction::Kind;

bool movesCamera(Kind k) {
    return k == Kind::kMove || k == Kind::kTurn || k == Kind::kOrbit || k == Kind::kReset;
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

ScriptRunner::ScriptRunner(std::vector<ScriptAction> actions, std::string name)
    : m_actions(std::move(actions)), m_name(std::move(name)) {}

bool ScriptRunner::step(ScriptHost& host, double now) {
    while (m_next < m_actions.size()) {
        const ScriptAction& a = m_actions[m_next];
        if (m_waiting) {
            const bool done = a.kind == Kind::kWaitPasses   ? m_waitPasses <= 0
                              : a.kind == Kind::kWaitFrames ? --m_framesLeft <= 0
                                                            : host.screenshotDone();
            if (!done) return true;
            m_waiting = false;
            ++m_next;
            continue;
        }
        switch (a.kind) {
            case Kind::kWaitPasses:
                // Passes begun after everything asked so far took effect (an overlay, a pick).
                m_waitRequests = host.requests();
                m_waitPasses = int(a.numbers[0]);
                m_waitFirstSerial = 0;
                m_waiting = true;
                continue;
            case Kind::kWaitFrames:
                m_framesLeft = int(a.numbers[0]);
                m_waiting = true;
                return true;
            case Kind::kScreenshot:
                host.requestScreenshot(a.text);
                m_waiting = true;
                return true;
            case Kind::kQuit:
                m_next = m_actions.size();
                return false;
            default: {
                const uint64_t before = host.requestedGeneration();
                try {
                    host.apply(a);
                } catch (const Error& e) {
                    throw Error(SourceLocation{m_name, a.line, 0}, e.what());
                }
                if (movesCamera(a.kind) && host.requestedGeneration() != before)
                    m_moves.push_back({a.line, host.requestedGeneration(), now});
                ++m_next;
            }
        }
    }
    return false;
}

void ScriptRunner::frameStarted(double now) {
    if (m_lastFrame >= 0) m_frameMs.push_back(1e3 * (now - m_lastFrame));
    m_lastFrame = now;
}

void ScriptRunner::imageShown(uint64_t generation, uint64_t requests, uint64_t serial, bool preview,
                              double now) {
    for (MoveLatency& m : m_moves) {
        if (m.generation != generation) continue;
        if (m.shownAt < 0) m.shownAt = now;
        if (!preview && m.passShownAt < 0) m.passShownAt = now;
    }
    if (preview) return;
    // Images are numbered as published, and those after the requests come in a row: the
    // passes waited for are counted from the first shown (one the window skipped between
    // two frames counts too).
    if (m_waiting && m_next < m_actions.size() && m_actions[m_next].kind == Kind::kWaitPasses &&
        requests >= m_waitRequests) {
        if (m_waitFirstSerial == 0) m_waitFirstSerial = serial;
        m_waitPasses =
            int(int64_t(m_actions[m_next].numbers[0]) - int64_t(serial - m_waitFirstSerial + 1));
    }
}

void ScriptRunner::writeLog(const std::string& path) const {
    nlohmann::json moves = nlohmann::json::array();
    double slowestImage = 0, slowestPass = 0;
    for (const MoveLatency& m : m_moves) {
        // A move followed by another before its first pass was shown has no latency of its own.
        if (m.passShownAt < 0) continue;
        moves.push_back({{"line", m.line},
                         {"first_image_s", m.shownAt - m.askedAt},
                         {"first_pass_s", m.passShownAt - m.askedAt}});
        slowestImage = std::max(slowestImage, m.shownAt - m.askedAt);
        slowestPass = std::max(slowestPass, m.passShownAt - m.askedAt);
    }
    double total = 0;
    for (double ms : m_frameMs) total += ms;
    const nlohmann::json j = {
        {"script", m_name},
        {"frames", m_frameMs.size()},
        {"frame_ms", m_frameMs},
        {"frame_ms_median", percentile(m_frameMs, 0.5)},
        {"frame_ms_p95", percentile(m_frameMs, 0.95)},
        {"frame_ms_max", percentile(m_frameMs, 1.0)},
        {"fps", total > 0 ? 1e3 * double(m_frameMs.size()) / total : 0.0},
        {"moves", moves},
        {"first_image_s_max", slowestImage},
        {"first_pass_s_max", slowestPass},
    };
    std::ofstream f(path);
    if (!(f << j.dump(2) << "\n")) throw Error(path + ": cannot write the view log");
}

std::string ScriptRunner::summary() const {
    double total = 0, slowestImage = 0, slowestPass = 0;
    for (double ms : m_frameMs) total += ms;
    for (const MoveLatency& m : m_moves)
        if (m.passShownAt >= 0) {
            slowestImage = std::max(slowestImage, m.shownAt - m.askedAt);
            slowestPass = std::max(slowestPass, m.passShownAt - m.askedAt);
        }
    return fmt::format(
        "view: {} frames, {:.1f} frames/s (median {:.1f} ms, 95th percentile {:.1f} ms); "
        "slowest move to its first image {:.2f} s, to its first pass {:.2f} s",
        m_frameMs.size(), total > 0 ? 1e3 * double(m_frameMs.size()) / total : 0.0,
        percentile(m_frameMs, 0.5), percentile(m_frameMs, 0.95), slowestImage, slowestPass);
}

}  // namespace viscache::view
