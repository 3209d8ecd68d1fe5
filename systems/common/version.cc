#include "systems/common/version.h"

#include "palpate_version.h"

namespace palpate {

const char* PalpateVersion() { return PALPATE_VERSION; }
const char* PalpateGitCommit() { return PALPATE_GIT_COMMIT; }

}  // namespace palpate
