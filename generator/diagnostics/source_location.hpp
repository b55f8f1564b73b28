#pragma once
#include <string>

namespace rtigen::diag {

// A position in a DSL source file: 1-based line and column (columns count UTF-8
// code points). `file` is the path as given to the generator or to `include`.
struct SourceLoc {
  std::string file;
  int line = 0;
  int col = 0;
};

}  // namespace rtigen::diag
