#include "interrupt.h"

#include <csignal>
#include <unistd.h>

namespace viscache::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};  ///< the first signal received

extern "C" void onSignal(int sig) {
    // Only async-signal-safe calls here: atomics, write and _exit.
    if (g_stop.exchange(true)) _exit(128 + sig);  // second signal: leave now, save nothing
    g_signal.store(sig);
    const char message[] = "\ninterrupted: finishing the current pass and saving the work so "
                           "far (signal again to quit at once)\n";
    ssize_t ignored = write(STDERR_FILENO, message, sizeof(message) - 1);
    (void)ignored;
}

}  // namespace

const std::atomic<bool>& installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return g_stop;
}

int interruptedExitCode() {
    const int sig = g_signal.load();
    return 128 + (sig > 0 ? sig : SIGINT);
}

}  // namespace viscache::cli
