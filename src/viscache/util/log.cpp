#include "viscache/util/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace viscache {

namespace {
std::atomic<bool> g_quiet{false};
std::atomic<bool> g_warningsShown{true};
std::atomic<int> g_warnings{0};
std::mutex g_mutex;
}  // namespace

void setQuiet(bool quiet) { g_quiet = quiet; }
bool isQuiet() { return g_quiet; }
int warningCount() { return g_warnings; }

void setWarningsShown(bool shown) { g_warningsShown = shown; }

void logWarning(const std::string& message) {
    ++g_warnings;
    if (!g_warningsShown) return;
    std::lock_guard<std::mutex> lock(g_mutex);
    std::fprintf(stderr, "warning: %s\n", message.c_str());
}

void logInfo(const std::string& message) {
    std::lock_guard<std::mutex> lock(g_mutex);
    std::fprintf(stderr, "%s\n", message.c_str());
}

}  // namespace viscache
