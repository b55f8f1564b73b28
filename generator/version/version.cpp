// The only file that includes the configure-time rtigen_version.h (see
// cmake/RtigenVersion.cmake): a new commit recompiles this file alone.
#include "version/version.hpp"

#include "rtigen_version.h"

namespace rtigen {

std::string version_number() { return RTIGEN_VERSION_NUMBER; }

std::string git_commit() { return RTIGEN_GIT_COMMIT; }

std::string version_string() {
  const std::string c = git_commit();
  return version_number() + (c.empty() ? std::string() : " (git " + c + ")");
}

}  // namespace rtigen
