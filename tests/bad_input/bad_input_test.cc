// The data-driven bad-input test: every tests/bad_input/*.cases file is read, and each case in it becomes one
// GoogleTest (BadInput/Case.Run/<file>_<case>, so ctest lists and runs each case by name). A case runs the palpate
// program with an argv (posix_spawn, never a shell) in a fresh empty folder and checks its exit code, the words its
// message must contain and the paths that must not exist afterwards. The format (tests/bad_input/README.md):
//
//   # a comment line
//   case press-target-force-negative        one block per case; a blank line ends it
//   file bad.yaml                           optional: writes {tmp}/bad.yaml with the lines up to `end`
//   tilt_deg: [1, 2
//   end
//   run press --scenario {tmp}/bad.yaml --out {tmp}/p     the arguments, split on spaces; '...' may hold spaces
//   exit 1                                  the expected exit code
//   says {tmp}/bad.yaml:2                   must appear in stdout + stderr (any number of lines)
//   absent {tmp}/p                          must not exist after the run (any number of lines)
//   timeout 30                              seconds before the run counts as a hang (default 60)
//
// Placeholders in run, file names and contents, says and absent: {tmp} the case's fresh folder (also the program's
// working directory), {fixtures} tests/bad_input/fixtures, {src} the source tree. A malformed .cases file is a
// failing test that names the file and line.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "systems/common/text_parse.h"

extern char** environ;

namespace palpate {
namespace {

namespace fs = std::filesystem;

/// A file the case writes into {tmp} before the run.
struct CaseFile {
  std::string name;     ///< relative to {tmp}, placeholders not yet expanded
  std::string content;  ///< the block's lines, each with '\n'
};

struct BadInputCase {
  std::string file;               ///< the .cases file
  int line = 0;                   ///< the line of `case`
  std::string name;               ///< as written after `case`
  std::vector<std::string> argv;  ///< run's words, placeholders not yet expanded
  std::vector<CaseFile> files;
  int exit_code = -1;
  std::vector<std::string> says;
  std::vector<std::string> absent;
  double timeout_s = 60.0;
  /// Non-empty: the .cases file could not be read; this entry's test fails with this text.
  std::string load_error;
};

/// A .cases file that does not follow the format: what() is "<file>:<line>: <what is wrong>".
class CasesFileError : public std::runtime_error {
 public:
  CasesFileError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(fmt::format("{}:{}: {}", file, line, what)) {}
};

/// The words of a `run` line: split on spaces; a word that starts with a single quote runs to the next single quote
/// that ends a word (followed by a space or the end of the line) and may hold spaces; '' is an empty word. A quote
/// inside a word (x';touch) is an ordinary character.
std::vector<std::string> SplitRunWords(const std::string& text, const std::string& file, int line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    if (text[i] == '\'') {
      std::size_t j = i + 1;
      while (j < n && !(text[j] == '\'' && (j + 1 == n || text[j + 1] == ' '))) ++j;
      if (j >= n)
        throw CasesFileError(file, line,
                             fmt::format("run: the quote at column {} is not closed (a quoted word "
                                         "ends with a quote followed by a space or the line's end)",
                                         i + 1 + 4));
      words.push_back(text.substr(i + 1, j - i - 1));
      i = j + 1;
      continue;
    }
    std::size_t j = i;
    while (j < n && text[j] != ' ') ++j;
    words.push_back(text.substr(i, j - i));
    i = j;
  }
  return words;
}

/// A name made of letters, digits, '-' and '_' (it becomes part of a GoogleTest name).
bool IsCaseName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

/// The cases of one .cases file's text. Throws CasesFileError naming file and line.
std::vector<BadInputCase> ParseCases(const std::string& text, const std::string& file) {
  std::vector<BadInputCase> cases;
  std::set<std::string> names;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool in_case = false;
  bool has_run = false, has_exit = false;
  CaseFile* open_file = nullptr;
  int open_file_line = 0;

  auto finish = [&]() {
    if (!in_case) return;
    const BadInputCase& c = cases.back();
    if (!has_run) throw CasesFileError(file, c.line, fmt::format("case '{}' has no 'run' line", c.name));
    if (!has_exit) throw CasesFileError(file, c.line, fmt::format("case '{}' has no 'exit' line", c.name));
    in_case = false;
  };

  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (open_file) {
      if (raw == "end")
        open_file = nullptr;
      else
        open_file->content += raw + "\n";
      continue;
    }
    if (raw.empty()) {
      finish();
      continue;
    }
    if (raw[0] == '#') continue;
    const std::size_t space = raw.find(' ');
    const std::string key = raw.substr(0, space);
    const std::string arg = space == std::string::npos ? "" : raw.substr(space + 1);
    if (key == "case") {
      if (in_case)
        throw CasesFileError(file, line_no,
                             fmt::format("'case' inside case '{}' (a blank line ends a case)", cases.back().name));
      if (!IsCaseName(arg))
        throw CasesFileError(file, line_no, fmt::format("case name '{}' must be letters, digits, '-' and '_'", arg));
      if (!names.insert(arg).second)
        throw CasesFileError(file, line_no, fmt::format("case '{}' is defined twice", arg));
      BadInputCase c;
      c.file = file;
      c.line = line_no;
      c.name = arg;
      cases.push_back(std::move(c));
      in_case = true;
      has_run = has_exit = false;
      continue;
    }
    if (!in_case)
      throw CasesFileError(file, line_no, fmt::format("'{}' outside a case (a case starts with 'case NAME')", key));
    BadInputCase& c = cases.back();
    if (key == "run") {
      if (has_run) throw CasesFileError(file, line_no, fmt::format("case '{}' has a second 'run' line", c.name));
      c.argv = SplitRunWords(arg, file, line_no);
      if (c.argv.empty()) throw CasesFileError(file, line_no, "run: no arguments");
      has_run = true;
    } else if (key == "exit") {
      if (has_exit) throw CasesFileError(file, line_no, fmt::format("case '{}' has a second 'exit' line", c.name));
      try {
        c.exit_code = static_cast<int>(ParseInteger(arg, "exit", 0, 255));
      } catch (const ParseError& e) { throw CasesFileError(file, line_no, e.what()); }
      has_exit = true;
    } else if (key == "says") {
      if (arg.empty()) throw CasesFileError(file, line_no, "says: no text");
      c.says.push_back(arg);
    } else if (key == "absent") {
      if (arg.empty()) throw CasesFileError(file, line_no, "absent: no path");
      c.absent.push_back(arg);
    } else if (key == "timeout") {
      try {
        c.timeout_s = ParseDouble(arg, "timeout", ValueRange::OpenClosed(0.0, 3600.0));
      } catch (const ParseError& e) { throw CasesFileError(file, line_no, e.what()); }
    } else if (key == "file") {
      const fs::path p(arg);
      if (arg.empty() || p.is_absolute() ||
          std::any_of(p.begin(), p.end(), [](const fs::path& part) { return part == ".." || part == "."; }))
        throw CasesFileError(file, line_no,
                             fmt::format("file: '{}' must be a relative path inside {{tmp}} (no "
                                         "'..')",
                                         arg));
      c.files.push_back({arg, ""});
      open_file = &c.files.back();
      open_file_line = line_no;
    } else if (key == "end") {
      throw CasesFileError(file, line_no, "'end' without a 'file' block");
    } else {
      throw CasesFileError(file, line_no,
                           fmt::format("unknown line '{}' (known: case, run, exit, says, absent, "
                                       "timeout, file ... end, # comment)",
                                       key));
    }
  }
  if (open_file)
    throw CasesFileError(file, open_file_line, fmt::format("file '{}' has no 'end' line", open_file->name));
  finish();
  return cases;
}

std::string CasesDir() { return std::string(PALPATE_SOURCE_DIR) + "/tests/bad_input"; }

/// A GoogleTest name: the file's stem and the case's name, '-' as '_'.
std::string TestName(const BadInputCase& c) {
  std::string name = fs::path(c.file).stem().string() + "_" + c.name;
  for (char& ch : name)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9'))) ch = '_';
  return name;
}

/// Every case of every .cases file, files in name order. A file that cannot be read or parsed gives one entry
/// that carries its error; so do two cases whose test names collide.
std::vector<BadInputCase> LoadAllCases() {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(CasesDir(), ec))
    if (entry.path().extension() == ".cases") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  std::vector<BadInputCase> all;
  if (files.empty()) {
    BadInputCase none;
    none.file = CasesDir() + "/none.cases";
    none.name = "no_cases_files";
    none.load_error = fmt::format("no *.cases files in {}", CasesDir());
    all.push_back(none);
    return all;
  }
  std::set<std::string> test_names;
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    std::vector<BadInputCase> cases;
    try {
      if (!in) throw CasesFileError(f, 0, "cannot read the file");
      cases = ParseCases(text.str(), f);
    } catch (const CasesFileError& e) {
      BadInputCase bad;
      bad.file = f;
      bad.name = "malformed_cases_file";
      bad.load_error = e.what();
      cases = {bad};
    }
    for (auto& c : cases) {
      if (!test_names.insert(TestName(c)).second) {
        c.load_error = fmt::format("{}:{}: case '{}' has the same test name as another case ({})", c.file, c.line,
                                   c.name, TestName(c));
        c.name += "_duplicate_" + std::to_string(c.line);
      }
      all.push_back(std::move(c));
    }
  }
  return all;
}

std::string Expand(std::string text, const std::map<std::string, std::string>& vars) {
  for (const auto& [key, value] : vars) {
    for (std::size_t pos = text.find(key); pos != std::string::npos; pos = text.find(key, pos + value.size()))
      text.replace(pos, key.size(), value);
  }
  return text;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RunResult {
  bool hung = false;
  bool signaled = false;
  int code = -1;       ///< exit code, or the signal's number if signaled
  std::string output;  ///< stdout then stderr
};

/// Runs exe with args in cwd (its own process group, stdin /dev/null, stdout and stderr to files in capture_dir);
/// after timeout_s the whole group is killed and the run counts as a hang.
RunResult Spawn(const std::string& exe, const std::vector<std::string>& args, const fs::path& cwd,
                const fs::path& capture_dir, double timeout_s) {
  const std::string out_path = (capture_dir / "stdout").string(), err_path = (capture_dir / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error(fmt::format("cannot start {}: {}", exe, std::strerror(rc)));

  RunResult r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    // WNOWAIT: the child stays a zombie, so its process group id cannot be reused before the group is killed.
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      r.hung = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Whatever is left of the group (the hung program, or a helper process it started and left behind).
  kill(-pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(status)) {
    r.signaled = true;
    r.code = WTERMSIG(status);
  } else {
    r.code = WEXITSTATUS(status);
  }
  r.output = ReadAll(out_path) + ReadAll(err_path);
  return r;
}

std::string Quoted(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args)
    s += (s.empty() ? "" : " ") + (a.empty() || a.find_first_of(" '\"$;") != std::string::npos ? "'" + a + "'" : a);
  return s;
}

// GoogleTest prints a failing test's parameter: the case's place, not its bytes.
void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.file << ":" << c.line << " (" << c.name << ")"; }

class Case : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(Case, Run) {
  const BadInputCase& c = GetParam();
  ASSERT_TRUE(c.load_error.empty()) << c.load_error;

  char root_template[] = "/tmp/palpate_bad_input_XXXXXX";
  const char* root_c = mkdtemp(root_template);
  ASSERT_NE(root_c, nullptr) << "mkdtemp: " << std::strerror(errno);
  const fs::path root(root_c);
  const fs::path tmp = root / "tmp";
  fs::create_directories(tmp);
  const std::map<std::string, std::string> vars = {
      {"{tmp}", tmp.string()}, {"{fixtures}", CasesDir() + "/fixtures"}, {"{src}", std::string(PALPATE_SOURCE_DIR)}};

  for (const auto& f : c.files) {
    const fs::path p = tmp / Expand(f.name, vars);
    fs::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << Expand(f.content, vars);
    ASSERT_TRUE(out.good()) << "cannot write " << p;
  }
  std::vector<std::string> args;
  for (const auto& a : c.argv) args.push_back(Expand(a, vars));

  const RunResult r = Spawn(PALPATE_EXE, args, tmp, root, c.timeout_s);
  const std::string where = fmt::format("{}:{}: case '{}': palpate {}", c.file, c.line, c.name, Quoted(args));
  const std::string output = r.output.size() > 6000 ? r.output.substr(0, 6000) + "\n[... cut]" : r.output;
  bool ok = true;
  if (r.hung) {
    ADD_FAILURE() << where << "\n  hang: did not exit within " << c.timeout_s << " s (process group killed)\n"
                  << "output:\n"
                  << output;
    ok = false;
  } else if (r.signaled) {
    ADD_FAILURE() << where << "\n  crashed: killed by signal " << r.code << " (" << strsignal(r.code) << ")\n"
                  << "output:\n"
                  << output;
    ok = false;
  } else if (r.code != c.exit_code) {
    ADD_FAILURE() << where << "\n  exit code " << r.code << ", expected " << c.exit_code << "\noutput:\n" << output;
    ok = false;
  }
  for (const auto& s : c.says) {
    const std::string text = Expand(s, vars);
    if (r.output.find(text) == std::string::npos) {
      ADD_FAILURE() << where << "\n  the output does not say '" << text << "'\noutput:\n" << output;
      ok = false;
    }
  }
  for (const auto& a : c.absent) {
    const std::string path = Expand(a, vars);
    std::error_code ec;
    if (fs::exists(fs::symlink_status(path, ec))) {
      ADD_FAILURE() << where << "\n  '" << path << "' exists after the run";
      ok = false;
    }
  }
  if (ok)
    fs::remove_all(root);
  else
    std::cerr << "bad input: the case's folder is kept: " << root << "\n";
}

INSTANTIATE_TEST_SUITE_P(BadInput, Case, ::testing::ValuesIn(LoadAllCases()),
                         [](const ::testing::TestParamInfo<BadInputCase>& info) { return TestName(info.param); });

// The format's reader itself: a malformed file is refused with its file and line.

std::string ErrorOf(const std::string& text) {
  try {
    ParseCases(text, "x.cases");
  } catch (const CasesFileError& e) { return e.what(); }
  return "";
}

TEST(CasesFormat, ReadsACase) {
  const auto cases = ParseCases(
      "# comment\n"
      "case a-b_1\n"
      "file sub/s.yaml\n"
      "# kept: a YAML comment\n"
      "\n"
      "tilt_deg: [1, 2\n"
      "end\n"
      "run press --material '' --out '{tmp}/a b' x';touch\n"
      "exit 2\n"
      "says --out\n"
      "says  two spaces\n"
      "absent {tmp}/PWNED\n"
      "timeout 2.5\n"
      "\n"
      "case second\n"
      "run graph\n"
      "exit 0\n",
      "x.cases");
  ASSERT_EQ(cases.size(), 2u);
  const BadInputCase& c = cases[0];
  EXPECT_EQ(c.name, "a-b_1");
  EXPECT_EQ(c.line, 2);
  EXPECT_EQ(c.argv, (std::vector<std::string>{"press", "--material", "", "--out", "{tmp}/a b", "x';touch"}));
  ASSERT_EQ(c.files.size(), 1u);
  EXPECT_EQ(c.files[0].name, "sub/s.yaml");
  EXPECT_EQ(c.files[0].content, "# kept: a YAML comment\n\ntilt_deg: [1, 2\n");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.says, (std::vector<std::string>{"--out", " two spaces"}));
  EXPECT_EQ(c.absent, (std::vector<std::string>{"{tmp}/PWNED"}));
  EXPECT_DOUBLE_EQ(c.timeout_s, 2.5);
  EXPECT_EQ(cases[1].name, "second");
  EXPECT_EQ(cases[1].line, 15);
  EXPECT_DOUBLE_EQ(cases[1].timeout_s, 60.0);
}

TEST(CasesFormat, MalformedFilesNameFileAndLine) {
  EXPECT_EQ(ErrorOf("case a\nexit 1\n"), "x.cases:1: case 'a' has no 'run' line");
  EXPECT_EQ(ErrorOf("case a\nrun press\n"), "x.cases:1: case 'a' has no 'exit' line");
  EXPECT_EQ(ErrorOf("case a\nrun press\nexit one\n").rfind("x.cases:3: ", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press\nexit 256\n").rfind("x.cases:3: ", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press\nexit 1\ntimeout -1\n").rfind("x.cases:4: ", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press\nexit 1\nexpect 2\n").rfind("x.cases:4: unknown line 'expect'", 0), 0u);
  EXPECT_EQ(ErrorOf("run press\n").rfind("x.cases:1: 'run' outside a case", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press 'x\nexit 1\n").rfind("x.cases:2: run: the quote", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nfile f\nx\nrun press\nexit 1\n"), "x.cases:2: file 'f' has no 'end' line");
  EXPECT_EQ(ErrorOf("case a\nfile ../f\nend\nrun press\nexit 1\n").rfind("x.cases:2: file:", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press\nexit 1\n\ncase a\nrun graph\nexit 0\n"),
            "x.cases:5: case 'a' is defined twice");
  EXPECT_EQ(ErrorOf("case a b\nrun press\nexit 1\n").rfind("x.cases:1: case name", 0), 0u);
  EXPECT_EQ(ErrorOf("case a\nrun press\ncase b\n").rfind("x.cases:3: 'case' inside case 'a'", 0), 0u);
}

// The runner itself: a hang is caught and its process group killed, a crash is not an exit code.
TEST(CasesRunner, KillsAHangAndReportsASignal) {
  char root_template[] = "/tmp/palpate_bad_input_XXXXXX";
  ASSERT_NE(mkdtemp(root_template), nullptr);
  const fs::path root(root_template);
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult hang = Spawn("/bin/sleep", {"30"}, root, root, 0.3);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(hang.hung);
  EXPECT_LT(waited, 5.0);
  const RunResult crash = Spawn("/bin/sh", {"-c", "kill -SEGV $$"}, root, root, 10.0);
  EXPECT_FALSE(crash.hung);
  EXPECT_TRUE(crash.signaled);
  EXPECT_EQ(crash.code, SIGSEGV);
  const RunResult exit3 = Spawn("/bin/sh", {"-c", "echo out; echo err >&2; exit 3"}, root, root, 10.0);
  EXPECT_FALSE(exit3.signaled);
  EXPECT_EQ(exit3.code, 3);
  EXPECT_EQ(exit3.output, "out\nerr\n");
  fs::remove_all(root);
}

}  // namespace
}  // namespace palpate
