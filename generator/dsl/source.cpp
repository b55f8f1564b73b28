// Loading and validating source files (see source.hpp).
#include "dsl/source.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "dsl/limits.hpp"

namespace rtigen::dsl {
namespace {

// Length of the UTF-8 sequence starting at s[i], or 0 if it is malformed (truncated,
// bad continuation, overlong, surrogate, above U+10FFFF).
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  unsigned cp;
  if (c >= 0xC2 && c <= 0xDF) { n = 2; cp = c & 0x1F; }
  else if (c >= 0xE0 && c <= 0xEF) { n = 3; cp = c & 0x0F; }
  else if (c >= 0xF0 && c <= 0xF4) { n = 4; cp = c & 0x07; }
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return 0;
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;
  return n;
}

// Rejects what is not text before any token is made, with the exact position.
void validate(const std::string& path, const std::string& text) {
  if (text.size() > limits::kMaxFileBytes)
    throw Error({path, 1, 1}, "file is too large (more than 1 MiB)");
  int line = 1, col = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0)
      throw Error({path, line, col}, "NUL byte in input: this is a binary file, not model text");
    std::size_t n = utf8_length(text, i);
    if (n == 0)
      throw Error({path, line, col}, "invalid UTF-8 byte sequence: the file must be UTF-8 text");
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      if (col > limits::kMaxLineChars)
        throw Error({path, line, col}, "line is too long (the limit is 10000 characters)");
      ++col;
    }
    i += n;
  }
}

}  // namespace

const SourceFile& SourceSet::add(const std::string& path, std::string text) {
  auto f = std::make_unique<SourceFile>();
  f->path = path;
  f->text = std::move(text);
  // Stored before validating, so that a validation error can show its line.
  auto& slot = files_[path];
  if (!slot) order_.push_back(path);
  slot = std::move(f);
  validate(path, slot->text);
  return *slot;
}

const SourceFile& SourceSet::load(const std::string& path, const SourceLoc& from) {
  auto it = files_.find(path);
  if (it != files_.end()) return *it->second;
  namespace fs = std::filesystem;
  std::error_code ec;
  SourceLoc where = from.line > 0 ? from : SourceLoc{path, 0, 0};
  fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(where, "cannot open '" + path + "': no such file");
  if (!fs::is_regular_file(st)) throw Error(where, "cannot read '" + path + "': not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(where, "cannot open '" + path + "'");
  // Read at most one byte more than the limit: a huge file is never read whole.
  std::string text(limits::kMaxFileBytes + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > limits::kMaxFileBytes)
    throw Error(where.line > 0 ? where : SourceLoc{path, 1, 1},
                "file '" + path + "' is too large (more than 1 MiB)");
  return add(path, std::move(text));
}

std::vector<SourceFile> SourceSet::files() const {
  std::vector<SourceFile> out;
  for (const std::string& p : order_) out.push_back(*files_.at(p));
  return out;
}

std::string SourceSet::line_text(const SourceLoc& loc) const {
  auto it = files_.find(loc.file);
  if (it == files_.end() || loc.line <= 0) return "";
  const std::string& t = it->second->text;
  std::size_t start = 0;
  for (int l = 1; l < loc.line; ++l) {
    start = t.find('\n', start);
    if (start == std::string::npos) return "";
    ++start;
  }
  std::size_t end = t.find('\n', start);
  std::string s = t.substr(start, end == std::string::npos ? std::string::npos : end - start);
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

}  // namespace rtigen::dsl
