#pragma once
// A one-line progress display (passes, rate, ETA) redrawn in place on a terminal.

#include <chrono>
#include <string>

namespace viscache {

/// Draws "label [#####     ] 12/64 passes  3.1 Msamples/s  ETA 0:12" on stderr when stderr
/// is a terminal and output is not quiet; does nothing otherwise.
class ProgressBar {
public:
    /// `total` units (0: unknown, then `timeLimit` seconds drive the ETA if set).
    ProgressBar(std::string label, int total, double timeLimit, bool enabled);
    ~ProgressBar();
    /// Reports that `done` units are complete after `elapsed` seconds, at `rate` per second
    /// of the secondary unit (e.g. samples).
    void update(int done, double elapsed, double rate, const char* rateUnit);
    /// Ends the line.
    void finish();

private:
    std::string m_label;
    int m_total;
    double m_timeLimit;
    bool m_enabled;
    bool m_drawn = false;
};

}  // namespace viscache
