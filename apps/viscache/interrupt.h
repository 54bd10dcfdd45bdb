#pragma once
// SIGINT/SIGTERM handling: the first signal asks the render to stop after its current pass
// (the image so far is saved); a second one exits at once.

#include <atomic>

namespace viscache::cli {

/// Installs the handlers and returns the flag they set.
const std::atomic<bool>& installInterruptHandlers();

/// Exit status for a render stopped by a signal (128 + SIGINT, as shells report it).
inline constexpr int kInterruptedExitCode = 130;

}  // namespace viscache::cli
