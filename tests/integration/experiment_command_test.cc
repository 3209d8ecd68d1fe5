// `palpate experiment` (examples/palpate/experiment.cc) refuses a surface pose the arm cannot follow, or an unknown
// material, before any press runs: exit code 1, a message that names the options and what is allowed, and no output
// directory.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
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

TEST(ExperimentCommand, UnreachableTiltIsRefusedBeforeAnyPress) {
  const std::string dir = testing::TempDir() + "/experiment_unreachable";
  std::filesystem::remove_all(dir);
  std::string out;
  const int code = RunCommand(std::string(PALPATE_EXE) + " experiment --out " + dir + " --tilt-deg 60,0", &out);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("--tilt-deg 60,0"), std::string::npos) << out;
  EXPECT_NE(out.find("beyond what the arm can follow"), std::string::npos) << out;
  EXPECT_NE(out.find("+-30 degrees"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir));  // refused before the first press wrote anything
}

TEST(ExperimentCommand, UnknownMaterialIsRefusedBeforeAnyPress) {
  const std::string dir = testing::TempDir() + "/experiment_unknown_material";
  std::filesystem::remove_all(dir);
  std::string out;
  const int code = RunCommand(std::string(PALPATE_EXE) + " experiment --out " + dir + " --materials aluminum,jelly", &out);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("material jelly"), std::string::npos) << out;
  EXPECT_NE(out.find("polyurethane_30oo"), std::string::npos) << out;  // the known ones are listed
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace palpate
