// The git revision the module was built from (cmake/git_revision.cmake writes the header at every
// build). In a file of its own so that a new revision recompiles only this file.
#include "sphsand_git_revision.hpp"

namespace sphsand::bind {

const char* git_revision() { return SPHSAND_GIT_REVISION; }

}  // namespace sphsand::bind
