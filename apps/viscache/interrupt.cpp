#include "interrupt.h"

#include <csignal>
#include <unistd.h>

namespace viscache::cli {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int) {
    if (g_stop.exchange(true)) _exit(kInterruptedExitCode);  // second signal: leave now
    const char message[] = "\ninterrupted: finishing the current pass and saving the image "
                           "(signal again to quit at once)\n";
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

}  // namespace viscache::cli
