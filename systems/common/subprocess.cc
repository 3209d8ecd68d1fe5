#include "systems/common/subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

namespace palpate {
namespace {

// Closes the descriptors it holds when it goes out of scope (every early throw below).
struct Fds {
  int fd[4] = {-1, -1, -1, -1};
  ~Fds() {
    for (int& f : fd) Close(f);
  }
  static void Close(int& f) {
    if (f >= 0) close(f);
    f = -1;
  }
};

std::runtime_error StartError(const std::string& program, const char* step, int err) {
  return std::runtime_error(fmt::format("cannot run {}: {}: {}{}", program, step, std::strerror(err),
                                        err == ENOENT ? " (is it installed and on PATH?)" : ""));
}

}  // namespace

SubprocessResult RunSubprocess(const std::vector<std::string>& argv, const SubprocessOptions& options) {
  if (argv.empty() || argv[0].empty()) throw std::invalid_argument("RunSubprocess: no program given");
  const std::string& program = argv[0];
  // The child's standard input is a socket, not a pipe: send(MSG_NOSIGNAL) to a child that exited early fails
  // with EPIPE instead of raising SIGPIPE in this process.
  Fds fds;  // 0, 1: stdin socket pair (parent, child); 2, 3: output pipe (read, write)
  int in[2], out[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, in) != 0) throw StartError(program, "socketpair", errno);
  fds.fd[0] = in[0];
  fds.fd[1] = in[1];
  if (pipe2(out, O_CLOEXEC) != 0) throw StartError(program, "pipe", errno);
  fds.fd[2] = out[0];
  fds.fd[3] = out[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[1], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDERR_FILENO);
  if (!options.working_dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, options.working_dir.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0) {
    if (!options.working_dir.empty() && spawned == ENOENT && access(options.working_dir.c_str(), X_OK) != 0)
      throw std::runtime_error(
          fmt::format("cannot run {}: its working folder '{}' does not exist", program, options.working_dir));
    throw StartError(program, "posix_spawnp", spawned);
  }
  Fds::Close(fds.fd[1]);
  Fds::Close(fds.fd[3]);

  SubprocessResult result;
  std::size_t sent = 0;
  if (options.input.empty()) Fds::Close(fds.fd[0]);
  char buf[4096];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.timeout_s);
  while (fds.fd[2] >= 0) {
    pollfd p[2] = {{fds.fd[2], POLLIN, 0}, {fds.fd[0], POLLOUT, 0}};
    const nfds_t n = fds.fd[0] >= 0 ? 2 : 1;
    int wait_ms = -1;
    if (options.timeout_s > 0.0) {
      const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0.0) {
        kill(pid, SIGKILL);
        result.timed_out = true;
        break;
      }
      wait_ms = static_cast<int>(left * 1000.0) + 1;
    }
    const int ready = poll(p, n, wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (ready == 0) continue;
    if (n == 2 && (p[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w =
          send(fds.fd[0], options.input.data() + sent, options.input.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (w > 0) sent += static_cast<std::size_t>(w);
      // Done, or the child stopped reading (it exited, or closed its input): what it made of it is in its status.
      if (sent == options.input.size() || (w < 0 && errno != EAGAIN && errno != EINTR)) Fds::Close(fds.fd[0]);
    }
    if (p[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t r = read(fds.fd[2], buf, sizeof(buf));
      if (r > 0) {
        result.output.append(buf, static_cast<std::size_t>(r));
      } else if (r == 0 || errno != EINTR) {
        Fds::Close(fds.fd[2]);
      }
    }
  }
  Fds::Close(fds.fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw StartError(program, "waitpid", errno);
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.term_signal = WTERMSIG(status);
  }
  return result;
}

std::string DescribeFailure(const std::string& program, const SubprocessResult& result) {
  if (result.ok()) return "";
  std::string output = result.output;
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  const std::string said = output.empty() ? std::string() : ": " + output;
  if (result.timed_out) return fmt::format("{} did not finish in time (killed){}", program, said);
  if (result.term_signal != 0)
    return fmt::format("{} was killed by signal {} ({}){}", program, result.term_signal, strsignal(result.term_signal),
                       said);
  return fmt::format("{} exited with status {}{}", program, result.exit_code, said);
}

}  // namespace palpate
