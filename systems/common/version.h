#pragma once
// The version and git commit this build of palpate was made from, for `palpate --version` and the provenance of
// every press (summary.json). The values come from the generated header palpate_version.h
// (systems/common/version.h.in); only version.cc includes it, so a new commit recompiles one file.

namespace palpate {

/// The project's version, e.g. "0.1.0".
const char* PalpateVersion();
/// The git commit of the build's source tree (40 hex digits, "-dirty" appended when tracked files had changes),
/// or "unknown" when the tree was not a git checkout.
const char* PalpateGitCommit();

}  // namespace palpate
