#include "support/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace viscache::test {

ChildProcess::ChildProcess(const std::vector<std::string>& argv,
                           const std::filesystem::path& stderrPath)
    : m_stderrPath(stderrPath) {
    if (argv.empty()) throw std::runtime_error("ChildProcess: no program");
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderrPath.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // The child starts with default signal dispositions, whatever the test runner set.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    int rc = posix_spawn(&m_pid, args[0], &actions, &attr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
}

ChildProcess::~ChildProcess() {
    if (!m_done && m_pid > 0) {
        ::kill(m_pid, SIGKILL);
        reap(true);
    }
}

void ChildProcess::signal(int sig) const {
    if (!m_done) ::kill(m_pid, sig);
}

std::string ChildProcess::stderrText() const {
    std::ifstream in(m_stderrPath, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool ChildProcess::reap(bool block) {
    if (m_done) return true;
    pid_t r;
    do {
        r = ::waitpid(m_pid, &m_status, block ? 0 : WNOHANG);
    } while (r < 0 && errno == EINTR);
    if (r == m_pid) m_done = true;
    return m_done;
}

bool ChildProcess::waitForStderr(const std::string& text, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
        if (stderrText().find(text) != std::string::npos) return true;
        if (reap(false)) return stderrText().find(text) != std::string::npos;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
}

ProcessResult ChildProcess::wait(double seconds) {
    ProcessResult result;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!reap(false)) {
        if (std::chrono::steady_clock::now() >= deadline) {
            ::kill(m_pid, SIGKILL);
            reap(true);
            result.timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (WIFEXITED(m_status)) result.exitCode = WEXITSTATUS(m_status);
    if (WIFSIGNALED(m_status) && !result.timedOut) result.signal = WTERMSIG(m_status);
    result.stderrText = stderrText();
    return result;
}

ProcessResult runProcess(const std::vector<std::string>& argv,
                         const std::filesystem::path& stderrPath, double seconds) {
    ChildProcess child(argv, stderrPath);
    return child.wait(seconds);
}

std::string viscacheBinary() { return VISCACHE_BINARY; }

}  // namespace viscache::test
