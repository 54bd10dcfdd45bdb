#include "viscache/util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "viscache/util/log.h"

namespace viscache {

ProgressBar::ProgressBar(std::string label, int total, double timeLimit, bool enabled)
    : m_label(std::move(label)), m_total(total), m_timeLimit(timeLimit),
      m_enabled(enabled && !isQuiet() && isatty(STDERR_FILENO)) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(int done, double elapsed, double rate, const char* rateUnit) {
    if (!m_enabled) return;
    double fraction = 0.0;
    if (m_total > 0) fraction = double(done) / m_total;
    if (m_timeLimit > 0) fraction = std::max(fraction, elapsed / m_timeLimit);
    fraction = std::min(fraction, 1.0);
    double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    constexpr int kWidth = 24;
    int filled = int(fraction * kWidth);
    std::string bar(size_t(filled), '#');
    bar.resize(kWidth, ' ');
    std::string count = m_total > 0 ? fmt::format("{}/{}", done, m_total) : fmt::format("{}", done);
    int etaS = int(eta + 0.5);
    std::fprintf(stderr, "\r%s [%s] %s passes  %.2f M%s/s  ETA %d:%02d   ", m_label.c_str(),
                 bar.c_str(), count.c_str(), rate * 1e-6, rateUnit, etaS / 60, etaS % 60);
    std::fflush(stderr);
    m_drawn = true;
}

void ProgressBar::finish() {
    if (m_drawn) std::fprintf(stderr, "\n");
    m_drawn = false;
}

}  // namespace viscache
