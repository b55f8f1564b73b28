#pragma once
// The version of this build of rtigen: printed by --version on every executable and
// written by the generator into every file it writes (the provenance stamp).
#include <string>

namespace rtigen {

// The project version from CMake, e.g. "0.1.0".
std::string version_number();
// The git commit the build was configured from (12 hex digits), "" outside a checkout.
std::string git_commit();
// "0.1.0 (git 0123456789ab)" or "0.1.0".
std::string version_string();

}  // namespace rtigen
