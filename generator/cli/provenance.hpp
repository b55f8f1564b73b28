#pragma once
// Provenance of generated files: which rtigen, which model text, which options. Every
// generated file starts with this stamp (as a comment in its own syntax) and
// report.json carries the same facts, so a C file found on an ECU can be traced back to
// its source. The stamp holds nothing that varies between runs (no date, no path), so
// the same input and version give the same bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "emit/model_emitter.hpp"

namespace rtigen::cli {

// FNV-1a, 64 bits (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over the
// bytes as they are: small, documented, and enough to tell two model texts apart
// (not a cryptographic hash).
std::uint64_t fnv1a64(const std::string& bytes, std::uint64_t h = 0xcbf29ce484222325ull);
// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

struct Provenance {
  std::string version;      // version_string()
  std::string source;       // the model file's name (no folder)
  std::string source_hash;  // hex64 of the sources' hash (see sources_hash)
  std::string options;      // the generator options, as a command line would give them
};

struct NamedText {
  std::string path, text;
};
// FNV-1a 64 over the model file and every file it includes, in the order read: for each,
// its path relative to the model file's folder, a NUL byte, its text, a NUL byte.
std::uint64_t sources_hash(const std::vector<NamedText>& relative_sources);

// The one-line stamp text (no comment markers).
std::string stamp_text(const Provenance& p);
// Prepends the stamp to each file in the comment syntax its name implies (C: /* */,
// CMake, Makefile: #, Markdown: an HTML comment); other files (copies of the model
// sources) are left as they are, byte for byte.
void stamp_files(std::vector<emit::GeneratedFile>& files, const Provenance& p);

}  // namespace rtigen::cli
