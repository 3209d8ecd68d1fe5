#pragma once
// RunSubprocess: runs another program (gnuplot, dot) the only way this project runs one: posix_spawnp with an
// argument vector, never through a shell, so no file name or value in an argument can become a command. The
// child gets `input` on its standard input (then end of file), its standard output and error are captured
// together, and its exit status is returned for the caller to check. It starts with SIGINT, SIGTERM and SIGPIPE
// at their default dispositions and an empty signal mask, whatever the parent blocked.

#include <string>
#include <vector>

namespace palpate {

struct SubprocessOptions {
  std::string input;        ///< written to the child's standard input, then closed
  std::string working_dir;  ///< empty: the parent's; else the child starts in this folder
  double timeout_s = 0.0;   ///< > 0: the child is killed (SIGKILL) once it has run this long
};

struct SubprocessResult {
  int exit_code = -1;      ///< the child's exit status; -1 if a signal ended it
  int term_signal = 0;     ///< the signal that ended it, or 0
  std::string output;      ///< standard output and standard error, interleaved as written
  bool timed_out = false;  ///< killed after SubprocessOptions::timeout_s

  bool ok() const { return exit_code == 0; }
};

/// Runs argv[0] (looked up on PATH when it has no slash) with arguments argv[1..]. Throws std::runtime_error
/// naming the program when it cannot be started (not installed, not executable, a missing working_dir).
SubprocessResult RunSubprocess(const std::vector<std::string>& argv, const SubprocessOptions& options = {});

/// "" for a child that exited 0, else a sentence naming the program and how it ended, with its output:
/// "gnuplot exited with status 1: <output>", "gnuplot was killed by signal 9", "gnuplot did not finish in time
/// (killed)".
std::string DescribeFailure(const std::string& program, const SubprocessResult& result);

}  // namespace palpate
