#pragma once
// Small helpers of the command-line tests.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rtigen_cli_test {

// The bytes of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace rtigen_cli_test
