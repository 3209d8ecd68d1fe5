#include "systems/common/version.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace palpate {
namespace {

// The top CMakeLists.txt of the source tree this test was built from (PALPATE_SOURCE_DIR, set by tests/CMakeLists.txt).
std::string TopCMakeLists() {
  std::ifstream in(std::filesystem::path(PALPATE_SOURCE_DIR) / "CMakeLists.txt");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Version, IsTheProjectsVersion) {
  const std::string version = PalpateVersion();
  EXPECT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+)"))) << version;
  const std::string cmake = TopCMakeLists();
  ASSERT_FALSE(cmake.empty());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(palpate VERSION (\d+\.\d+\.\d+))")));
  EXPECT_EQ(version, m[1].str());
}

TEST(Version, CommitIsAFullHashOrUnknown) {
  const std::string commit = PalpateGitCommit();
  EXPECT_TRUE(std::regex_match(commit, std::regex(R"([0-9a-f]{40}(-dirty)?|unknown)"))) << commit;
}

}  // namespace
}  // namespace palpate
