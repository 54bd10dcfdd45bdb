#pragma once
// SIGINT/SIGTERM handling: the first signal asks the render (or cache refinement) to stop
// after its current pass or step, so the work so far is saved; a second one exits at once.

#include <atomic>

namespace viscache::cli {

/// Installs the handlers (again is harmless) and returns the flag they set.
const std::atomic<bool>& installInterruptHandlers();

/// Exit status for work stopped by a signal: 128 + its number, as shells report it (130 for
/// SIGINT, 143 for SIGTERM); 130 when no signal has arrived.
int interruptedExitCode();

}  // namespace viscache::cli
