#include "emit/kernel_text.hpp"

#include <cctype>
#include <sstream>

#include "kernels/kernel_registry.hpp"

namespace rtigen::emit {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string with_prefix(std::string_view text, const std::string& prefix) {
  const std::string lower_p = prefix + "_", upper_p = upper(prefix) + "_";
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (size_t i = 0; i < text.size();) {
    // Replace only at the start of an identifier (rti_ inside another name stays).
    bool start = i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_');
    if (start && text.compare(i, 4, "rti_") == 0) {
      out += lower_p;
      i += 4;
    } else if (start && text.compare(i, 4, "RTI_") == 0) {
      out += upper_p;
      i += 4;
    } else {
      out += text[i++];
    }
  }
  return out;
}

namespace {

// The text of a kernel file without its #include "..." lines, where an include of a
// .c file (a part of a kernel kept in files of one job, as qp_dense.c's qp_dense/*.c)
// is replaced by that part's text after its opening comment (the comment introduces
// the file in the source tree; the unit reads as the one file it is compiled as).
std::string kernel_body(std::string_view name, bool part) {
  std::istringstream in{std::string(kernels::source(name))};
  std::string body, line;
  bool skip = false;  // in a part's opening comment
  for (bool first = true; std::getline(in, line); first = false) {
    if (part && first) skip = line.rfind("/*", 0) == 0;
    if (skip) {
      skip = line.find("*/") == std::string::npos;
      continue;
    }
    if (line.rfind("#include \"", 0) != 0) {
      body += line + "\n";
      continue;
    }
    const std::string file = line.substr(10, line.find('"', 10) - 10);
    if (file.size() > 2 && file.compare(file.size() - 2, 2, ".c") == 0)
      body += kernel_body(file.substr(file.rfind('/') + 1), true);
  }
  return body;
}

}  // namespace

std::string kernel_text(std::string_view name, const std::string& prefix) {
  return "/* ---- kernel " + std::string(name) + " ---- */\n" + with_prefix(kernel_body(name, false), prefix);
}

}  // namespace rtigen::emit
