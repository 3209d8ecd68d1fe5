// `palpate experiment` (examples/palpate/experiment.cc) refuses a surface pose the arm cannot follow, or an unknown
// material, before any press runs: exit code 2 (the command line is wrong), a message that names the option, the value
// and what is allowed, and no output directory. A run of some of the materials says so in its results.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#ifndef PALPATE_EXE
#error "PALPATE_EXE (the palpate binary's path) must be defined by tests/CMakeLists.txt"
#endif

namespace palpate {
namespace {

// Runs a shell command, returns its exit code and fills *out with stdout and stderr.
int RunCommand(const std::string& command, std::string* out) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), pipe)) *out += buf;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs `palpate experiment --out DIR ARGS` into a fresh DIR under the test's temp dir; returns the exit code.
int RunExperimentCommand(const std::string& name, const std::string& args, std::string* dir, std::string* out) {
  *dir = testing::TempDir() + "/" + name;
  std::filesystem::remove_all(*dir);
  return RunCommand(std::string(PALPATE_EXE) + " experiment --out " + *dir + " " + args, out);
}

TEST(ExperimentCommand, UnreachableTiltIsRefusedBeforeAnyPress) {
  std::string dir, out;
  const int code = RunExperimentCommand("experiment_unreachable", "--tilt-deg 60,0", &dir, &out);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("--tilt-deg (value 1 of '60,0'): '60' is out of range (allowed: in [-30, 30])"), std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(dir));  // refused before the first press wrote anything
}

TEST(ExperimentCommand, UnknownMaterialIsRefusedBeforeAnyPress) {
  std::string dir, out;
  const int code = RunExperimentCommand("experiment_unknown_material", "--materials aluminum,jelly", &dir, &out);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("--materials: 'jelly' is not one of"), std::string::npos) << out;
  EXPECT_NE(out.find("polyurethane_30oo"), std::string::npos) << out;  // the known ones are listed
  EXPECT_FALSE(std::filesystem::exists(dir));
}

// Wording follows what ran: two materials are "two of the seed paper's five", the index "orders both", and no
// sentence claims all five.
TEST(ExperimentCommand, TwoMaterialsAreReportedAsTwo) {
  std::string dir, out;
  const int code =
      RunExperimentCommand("experiment_two_materials", "--materials polyurethane_30oo,aluminum --jobs 2", &dir, &out);
  ASSERT_EQ(code, 0) << out;
  std::ifstream in(dir + "/results.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("two of the seed paper's five materials"), std::string::npos) << md;
  EXPECT_NE(md.find("the compliance index orders both: "), std::string::npos) << md;
  EXPECT_EQ(md.find("all five"), std::string::npos) << md;
  // The paper's findings beside this run's (diagrams/paper_findings.h), after the table: aluminium is pressed, so
  // the servo's row on it has a verdict.
  EXPECT_NE(md.find("## Paper vs this run"), std::string::npos) << md;
  EXPECT_LT(md.find("the compliance index orders both"), md.find("## Paper vs this run")) << md;
  const std::size_t servo = md.find("| servo | settles in the hold (aluminium) |");
  ASSERT_NE(servo, std::string::npos) << md;
  const std::string row = md.substr(servo, md.find('\n', servo) - servo);
  const auto ends_with = [&](const std::string& tail) {
    return row.size() >= tail.size() && row.compare(row.size() - tail.size(), tail.size(), tail) == 0;
  };
  EXPECT_TRUE(ends_with("| yes |") || ends_with("| no |")) << row;
}

}  // namespace
}  // namespace palpate
