#pragma once
// The one error type of the generator. Everything that is wrong with an input file,
// from a stray NUL byte to a state without `der` or a horizon the emitter cannot
// build, is thrown as diag::Error and printed with format_diagnostic, so every message
// has the same shape. The front end (dsl/), the model, the problem layer (ocp/) and
// the emitters all report through it; it depends on none of them.
#include <stdexcept>
#include <string>
#include <vector>

#include "diagnostics/source_location.hpp"

namespace rtigen::diag {

class Error : public std::runtime_error {
 public:
  Error(SourceLoc loc, std::string message);
  SourceLoc loc;        // line 0 = no position (e.g. a command-line override)
  std::string message;  // without the "error:" prefix
  // The text of line loc.line, filled in by parse_file / parse_string before the
  // error leaves the front end (the thrower does not need access to the source).
  std::string source_line;
  // The further errors of the same run, in the order they were found (the front end
  // reports every error it can find, up to kMaxErrors); `too_many` when it stopped
  // looking there.
  std::vector<Error> more;
  bool too_many = false;
};

// The most errors one run reports; past them it stops with "too many errors".
constexpr int kMaxErrors = 20;

// "file:line:col: error: message", then the source line and a caret under the column
// (columns count UTF-8 code points; tabs in the line are copied so the caret lines up),
// for `e` and each of e.more, then the "too many errors" line if e.too_many. Ends with
// a newline.
std::string format_diagnostic(const Error& e);

// "file:line:col" (or "file" when there is no line): for messages that mention a
// second place ("first defined at ...").
std::string to_string(const SourceLoc& loc);

}  // namespace rtigen::diag
