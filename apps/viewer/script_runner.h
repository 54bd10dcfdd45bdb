#pragma once
// Runs a view script's actions against the viewer, frame by frame: actions that change
// something run at once, waits and screenshots hold the script until the window has shown
// what they wait for. Records the UI's frame times and how long each camera move took to
// show its first pass (the --log file).

#include <functional>
#include <string>
#include <vector>

#include "view_script.h"

namespace viscache::view {

/// What the script needs of the viewer.
class ScriptHost {
public:
    virtual ~ScriptHost() = default;
    /// Applies an action that does not wait (move, set, save-image, ...); throws Error if it fails.
    virtual void apply(const ScriptAction& action) = 0;
    /// Generation the latest camera or settings change asked for.
    virtual uint64_t requestedGeneration() const = 0;
    /// Requests made of the renderer so far (RenderWorker::requests).
    virtual uint64_t requests() const = 0;
    /// Asks for a screenshot of the next frame drawn into `path`.
    virtual void requestScreenshot(const std::string& path) = 0;
    /// True once the screenshot asked for was written.
    virtual bool screenshotDone() const = 0;
};

class ScriptRunner {
public:
    ScriptRunner(std::vector<ScriptAction> actions, std::string name);

    /// Called once per frame after it was drawn: runs actions until one waits. Returns false
    /// when the script is over (a quit or its end).
    bool step(ScriptHost& host, double now);
    /// A frame began at `now` (seconds): its interval to the last one is logged.
    void frameStarted(double now);
    /// A new image was shown at `now`, of `generation`, rendered after `requests` requests
    /// took effect; `serial` numbers the images as the renderer published them, `preview`
    /// tells a preview from a pass. Passes count for wait-passes; the first image of a
    /// generation ends the latency of the move that asked for it, its first pass the latency
    /// to a full pass.
    void imageShown(uint64_t generation, uint64_t requests, uint64_t serial, bool preview,
                    double now);
    /// Writes the log (JSON) to `path`; Error naming the file when it cannot.
    void writeLog(const std::string& path) const;
    /// One line: frames per second and the slowest move's latency.
    std::string summary() const;

private:
    struct MoveLatency {
        int line;
        uint64_t generation;
        double askedAt, shownAt = -1, passShownAt = -1;
    };
    std::vector<ScriptAction> m_actions;
    std::string m_name;
    size_t m_next = 0;
    // The action waiting, if any.
    bool m_waiting = false;
    uint64_t m_waitRequests = 0;  // wait-passes counts images rendered after these requests
    int m_waitPasses = 0, m_framesLeft = 0;
    uint64_t m_waitFirstSerial = 0;
    std::vector<double> m_frameMs;
    double m_lastFrame = -1;
    std::vector<MoveLatency> m_moves;
};

}  // namespace viscache::view
