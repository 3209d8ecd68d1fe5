#pragma once
// The built `palpate` program run as a child process by the integration tests (PALPATE_EXE, tests/CMakeLists.txt).

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef PALPATE_EXE
#error "PALPATE_EXE (the palpate binary's path) must be defined by tests/CMakeLists.txt"
#endif

namespace palpate::test_support {

using Clock = std::chrono::steady_clock;

inline double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Polls `ready` every 20 ms for up to timeout_s; whether it became true.
inline bool WaitFor(const std::function<bool()>& ready, double timeout_s) {
  const auto t0 = Clock::now();
  while (Since(t0) < timeout_s) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// A short temporary folder /tmp/<prefix>XXXXXX (a Unix socket's path must fit sun_path's 108 bytes), removed at
/// the end unless PALPATE_KEEP_TMP is set.
struct ShortTempDir {
  std::string path;
  explicit ShortTempDir(const std::string& prefix) {
    std::string tmpl = "/tmp/" + prefix + "XXXXXX";
    const char* p = mkdtemp(tmpl.data());
    path = p != nullptr ? p : "";
  }
  ~ShortTempDir() {
    if (!path.empty() && std::getenv("PALPATE_KEEP_TMP") == nullptr) std::filesystem::remove_all(path);
  }
  ShortTempDir(const ShortTempDir&) = delete;
  ShortTempDir& operator=(const ShortTempDir&) = delete;
};

/// `palpate args...` in the background, its stdout and stderr to `log`; killed (SIGKILL) if still running when
/// destroyed.
class PalpateChild {
 public:
  PalpateChild(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      std::FILE* f = std::fopen(log.c_str(), "w");
      if (f != nullptr) {
        dup2(fileno(f), 1);
        dup2(fileno(f), 2);
      }
      std::vector<std::string> copy = args;
      std::string exe = PALPATE_EXE;
      std::vector<char*> argv = {exe.data()};
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      std::perror("execv");
      _exit(127);
    }
  }
  ~PalpateChild() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status_, 0);
    }
  }
  PalpateChild(const PalpateChild&) = delete;
  PalpateChild& operator=(const PalpateChild&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int sig) { kill(pid_, sig); }
  /// Waits up to timeout_s for the child to exit; false (and the child killed) past it.
  bool Wait(double timeout_s) {
    const auto t0 = Clock::now();
    while (Since(t0) < timeout_s) {
      if (waitpid(pid_, &status_, WNOHANG) == pid_) {
        reaped_ = true;
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    reaped_ = true;
    return false;
  }
  /// The exit code, or -1 if the child has not exited normally (yet).
  int exit_code() const { return reaped_ && WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }
  bool exited_with(int code) const { return exit_code() == code; }
  bool exited_normally() const { return exited_with(0); }
  bool killed_by(int sig) const { return reaped_ && WIFSIGNALED(status_) && WTERMSIG(status_) == sig; }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

}  // namespace palpate::test_support
