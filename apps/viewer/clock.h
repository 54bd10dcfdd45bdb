#pragma once
// The viewer's clock: seconds on the steady clock, which the window and the render thread
// compare (a move's time against the time its first pass was shown).

#include <chrono>

namespace viscache::view {

inline double secondsNow() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace viscache::view
