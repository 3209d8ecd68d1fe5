#include "systems/common/subprocess.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

namespace palpate {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the system's temp folder whose own name holds a quote, spaces and a command substitution.
fs::path HostileDir(const std::string& test) {
  const fs::path d = fs::temp_directory_path() /
                     ("palpate subprocess " + test + " x';touch INJECTED;' $(touch INJECTED2) `touch INJECTED3`");
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void ExpectNoInjection(const fs::path& d) {
  for (const char* name : {"INJECTED", "INJECTED2", "INJECTED3"}) {
    EXPECT_FALSE(fs::exists(d / name)) << name;
    EXPECT_FALSE(fs::exists(fs::current_path() / name)) << name;
    EXPECT_FALSE(fs::exists(d.parent_path() / name)) << name;
  }
}

TEST(SubprocessTest, ArgumentsReachTheProgramVerbatimWithoutAShell) {
  const fs::path d = HostileDir("args");
  const std::vector<std::string> words = {"a'b",
                                          "two words",
                                          "$(touch " + (d / "INJECTED").string() + ")",
                                          "`touch " + (d / "INJECTED").string() + "`",
                                          "x;touch INJECTED;",
                                          "*"};
  std::vector<std::string> argv = {"printf", "[%s]\n"};
  argv.insert(argv.end(), words.begin(), words.end());
  const SubprocessResult r = RunSubprocess(argv);
  ASSERT_TRUE(r.ok()) << DescribeFailure("printf", r);
  std::string expected;
  for (const auto& w : words) expected += "[" + w + "]\n";
  EXPECT_EQ(r.output, expected);
  ExpectNoInjection(d);
  fs::remove_all(d);
}

TEST(SubprocessTest, WritesTheInputToStdinAndCapturesBothOutputs) {
  std::string input;
  for (int i = 0; i < 200000; ++i) input += "line " + std::to_string(i) + "\n";  // ~2 MB: more than a pipe holds
  const SubprocessResult r = RunSubprocess({"cat"}, {input, ""});
  ASSERT_TRUE(r.ok()) << DescribeFailure("cat", r);
  EXPECT_EQ(r.output.size(), input.size());
  EXPECT_EQ(r.output, input);
  // Standard error goes into the same output.
  const SubprocessResult e = RunSubprocess({"ls", "/no/such/path/for/palpate"});
  EXPECT_FALSE(e.ok());
  EXPECT_NE(e.output.find("/no/such/path/for/palpate"), std::string::npos) << e.output;
}

TEST(SubprocessTest, RunsInTheWorkingFolderAskedFor) {
  const fs::path d = HostileDir("cwd");
  const SubprocessResult r = RunSubprocess({"touch", "made here"}, {"", d.string()});
  ASSERT_TRUE(r.ok()) << DescribeFailure("touch", r);
  EXPECT_TRUE(fs::exists(d / "made here"));
  const SubprocessResult pwd = RunSubprocess({"pwd", "-P"}, {"", d.string()});
  EXPECT_EQ(pwd.output, fs::canonical(d).string() + "\n");
  ExpectNoInjection(d);
  EXPECT_THROW(RunSubprocess({"pwd"}, {"", (d / "missing").string()}), std::runtime_error);
  fs::remove_all(d);
}

TEST(SubprocessTest, ReportsTheExitStatusAndTheProgram) {
  const SubprocessResult r = RunSubprocess({"false"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(DescribeFailure("false", r), "false exited with status 1");
  EXPECT_EQ(DescribeFailure("true", RunSubprocess({"true"})), "");
  const SubprocessResult killed = RunSubprocess({"sh", "-c", "kill -9 $$"});
  EXPECT_EQ(killed.exit_code, -1);
  EXPECT_EQ(killed.term_signal, 9);
  EXPECT_NE(DescribeFailure("sh", killed).find("killed by signal 9"), std::string::npos);
  try {
    RunSubprocess({"palpate-no-such-program"});
    FAIL() << "a missing program must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("palpate-no-such-program"), std::string::npos) << e.what();
  }
}

TEST(SubprocessTest, AChildPastItsTimeoutIsKilled) {
  const auto t0 = std::chrono::steady_clock::now();
  SubprocessOptions o;
  o.timeout_s = 0.3;
  const SubprocessResult r = RunSubprocess({"sleep", "20"}, o);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.ok());
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_NE(DescribeFailure("sleep", r).find("did not finish in time"), std::string::npos);
}

TEST(SubprocessTest, AChildThatStopsReadingEarlyDoesNotKillTheParent) {
  // head exits after one line; the rest of the input meets a closed socket (EPIPE, no SIGPIPE here).
  const SubprocessResult r = RunSubprocess({"head", "-n", "1"}, {"one\n" + std::string(4 << 20, 'x'), ""});
  EXPECT_TRUE(r.ok()) << DescribeFailure("head", r);
  EXPECT_EQ(r.output, "one\n");
}

}  // namespace
}  // namespace palpate
