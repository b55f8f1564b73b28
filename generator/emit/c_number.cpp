#include "emit/c_number.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace rtigen::emit {

std::string c_number(double v) {
  if (std::isnan(v)) return "(HUGE_VAL - HUGE_VAL)";
  if (std::isinf(v)) return v > 0 ? "HUGE_VAL" : "(-HUGE_VAL)";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  if (s[0] == '-') s = "(" + s + ")";
  return s;
}

}  // namespace rtigen::emit
