#pragma once
// Running the real `viscache` program from tests: its exit status, whether a signal killed
// it, and what it wrote to stderr (the CLI's contract is one clear line and an exit code).

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace viscache::test {

/// How a child process ended.
struct ProcessResult {
    int exitCode = -1;      ///< exit status when it exited normally, else -1
    int signal = 0;         ///< the signal that killed it (0: none)
    bool timedOut = false;  ///< killed by the test after its time limit
    std::string stderrText;
};

/// A child process with stdout discarded and stderr written to a file (readable while the
/// child runs, so a test can wait for a message before it signals).
class ChildProcess {
public:
    /// Starts `argv` (argv[0] is the program's path); stderr goes to `stderrPath`.
    /// Throws std::runtime_error when it cannot be started.
    ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& stderrPath);
    /// Kills and reaps the child if it still runs.
    ~ChildProcess();
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    pid_t pid() const { return m_pid; }
    /// Sends `signal` to the child.
    void signal(int signal) const;
    /// What the child has written to stderr so far.
    std::string stderrText() const;
    /// Waits up to `seconds` for stderr to contain `text`; false if it did not (or the child
    /// ended first without writing it).
    bool waitForStderr(const std::string& text, double seconds);
    /// Waits up to `seconds` for the child to end, then kills it (timedOut = true).
    ProcessResult wait(double seconds);

private:
    bool reap(bool block);

    pid_t m_pid = -1;
    std::filesystem::path m_stderrPath;
    bool m_done = false;
    int m_status = 0;
};

/// Runs `argv` to completion (killed after `seconds`) and returns how it ended.
ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::filesystem::path& stderrPath, double seconds = 30.0);

/// The path of the `viscache` program built with these tests.
std::string viscacheBinary();

}  // namespace viscache::test
