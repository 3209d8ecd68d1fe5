#pragma once
// Tests that read ../shared (recordings kept beside the repository, not in it) skip when it is missing, so a fresh
// clone's suite passes; with CI=true in the environment they fail instead, so CI cannot pass them silently.
//
//   if (runs.empty()) {
//     if (test::SharedDataRequired()) GTEST_FAIL() << "... not found under " << PALPATE_SHARED_DIR;
//     GTEST_SKIP() << "... not found under " << PALPATE_SHARED_DIR;
//   }

#include <cstdlib>
#include <cstring>

namespace palpate::test {

/// True when the environment has CI=true: missing ../shared data is then a failure.
inline bool SharedDataRequired() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

}  // namespace palpate::test
