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

std::string kernel_text(std::string_view name, const std::string& prefix) {
  std::istringstream in{std::string(kernels::source(name))};
  std::string body, line;
  while (std::getline(in, line)) {
    if (line.rfind("#include \"", 0) == 0) continue;
    body += line + "\n";
  }
  return "/* ---- kernel " + std::string(name) + " ---- */\n" + with_prefix(body, prefix);
}

}  // namespace rtigen::emit
