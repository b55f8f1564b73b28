#pragma once
// Source files of one front-end run: loaded once, validated (size, NUL bytes, UTF-8,
// line length) before the lexer sees them, and kept so that diagnostics can show the
// offending line even when the error is found late (in elaboration).
#include <map>
#include <memory>
#include <string>

#include "dsl/diagnostics.hpp"

namespace rtigen::dsl {

struct SourceFile {
  std::string path;  // as given (top level) or resolved against the includer
  std::string text;
};

class SourceSet {
 public:
  // Reads and validates `path`. `from` is where it was asked for (the include
  // statement; line 0 for the top-level file): a missing file is reported there.
  const SourceFile& load(const std::string& path, const SourceLoc& from);
  // Validates and stores text that did not come from disk (parse_string).
  const SourceFile& add(const std::string& path, std::string text);
  // The text of loc.line in loc.file ("" if unknown).
  std::string line_text(const SourceLoc& loc) const;
  // Fills e.source_line from the stored files; every error leaves through here.
  void attach_line(Error& e) const { e.source_line = line_text(e.loc); }

 private:
  std::map<std::string, std::unique_ptr<SourceFile>> files_;
};

}  // namespace rtigen::dsl
