#pragma once
// Diagnostics to stderr. Warnings are always counted; --quiet silences info and progress.

#include <fmt/format.h>

#include <string>

namespace viscache {

/// Global verbosity: quiet suppresses info messages and progress output (not warnings).
void setQuiet(bool quiet);
bool isQuiet();
/// Also no warnings (they are still counted): the ranks of an MPI job other than rank 0,
/// which would repeat rank 0's.
void setWarningsShown(bool shown);

/// Prints "warning: <message>" to stderr.
void logWarning(const std::string& message);
/// Prints an informational line to stderr unless quiet.
void logInfo(const std::string& message);
/// Number of warnings printed so far (tests use it to check that a warning was issued).
int warningCount();

template <typename... Args>
void warn(fmt::format_string<Args...> f, Args&&... args) {
    logWarning(fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void info(fmt::format_string<Args...> f, Args&&... args) {
    if (!isQuiet()) logInfo(fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace viscache
