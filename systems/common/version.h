#pragma once
// palpate's version (project(VERSION) of the top CMakeLists.txt) and the git commit it was built from, both written
// into a generated source at build time (cmake/PalpateVersion.cmake): the commit is re-read at every build, so it
// names what was compiled, with "-dirty" when tracked files differed from it, and "unknown" outside a git checkout.

namespace palpate {

/// "MAJOR.MINOR.PATCH", e.g. "0.1.0".
const char* PalpateVersion();
/// The commit's abbreviated hash (12 hex digits), "-dirty" appended when the checkout had uncommitted changes to
/// tracked files; "unknown" when the source is not a git checkout (or git is missing).
const char* PalpateGitCommit();

}  // namespace palpate
