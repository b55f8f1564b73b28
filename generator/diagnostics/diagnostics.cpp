// Rendering of dsl::Error as a compiler-style diagnostic.
#include <string>
#include <vector>

#include "diagnostics/error.hpp"

namespace rtigen::diag {

std::string to_string(const SourceLoc& loc) {
  if (loc.line <= 0) return loc.file;
  return loc.file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.col);
}

Error::Error(SourceLoc l, std::string m)
    : std::runtime_error(to_string(l) + ": error: " + m), loc(std::move(l)), message(std::move(m)) {}

namespace {

// Splits a UTF-8 line into code points (as byte strings). The front end validates UTF-8
// before lexing, but a diagnostic must never misbehave, so stray bytes become '?'.
std::vector<std::string> code_points(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    unsigned char c = static_cast<unsigned char>(s[i]);
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k)
      ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (!ok || c == 0 || (c < 0x20 && c != '\t') || c == 0x7F) {
      out.push_back("?");
      ++i;
    } else {
      out.push_back(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

std::string format_one(const Error& e) {
  std::string out = to_string(e.loc) + ": error: " + e.message + "\n";
  if (e.loc.line <= 0 || e.source_line.empty()) return out;
  std::vector<std::string> cps = code_points(e.source_line);
  // Show a window of at most ~160 code points around the column: a 10,000-character
  // line would bury the message.
  const int col = e.loc.col < 1 ? 1 : e.loc.col;
  const int n = static_cast<int>(cps.size());
  int first = 0, last = n;
  if (n > 160) {
    first = col - 80 < 0 ? 0 : col - 80;
    last = first + 160 < n ? first + 160 : n;
  }
  std::string text, caret;
  if (first > 0) { text += "..."; caret += "   "; }
  for (int i = first; i < last; ++i) text += cps[i];
  if (last < n) text += "...";
  for (int i = first; i < col - 1 && i < n; ++i) caret += cps[i] == "\t" ? "\t" : " ";
  for (int i = n; i < col - 1; ++i) caret += " ";  // column just past the end
  out += text + "\n" + caret + "^\n";
  return out;
}

}  // namespace

std::string format_diagnostic(const Error& e) {
  std::string out = format_one(e);
  for (const Error& m : e.more) out += format_one(m);
  if (e.too_many)
    out += (e.loc.file.empty() ? std::string("rtigen") : e.loc.file) +
           ": error: too many errors; stopped after the first " + std::to_string(kMaxErrors) + "\n";
  return out;
}

}  // namespace rtigen::diag
