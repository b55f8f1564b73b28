#include "emit/table_functions.hpp"

#include <cctype>
#include <sstream>

#include "emit/c_number.hpp"

namespace rtigen::emit {

std::string table_function_name(const std::string& prefix, const sym::PiecewisePoly& t) {
  return prefix + "_table_" + t.name;
}

std::string table_definition(const std::string& prefix, const std::string& real,
                             const sym::PiecewisePoly& t) {
  const std::string f = table_function_name(prefix, t);
  std::string guard = f;
  for (char& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const int n = t.segments(), w = t.degree + 1;
  int cap = 1;  // ceil(log2(n)) + 1 halvings always suffice
  for (int m = 1; m < n; m *= 2) ++cap;
  std::ostringstream s;
  s << "#ifndef " << guard << "\n#define " << guard << "\n";
  s << "/* table " << t.name << ": degree " << t.degree << " on " << n << " segment"
    << (n > 1 ? "s" : "") << ", "
    << (t.outside == sym::Outside::Clamp ? "clamped"
        : t.outside == sym::Outside::Zero ? "zero" : "extrapolated")
    << " outside [" << c_number(t.x.front()) << ", " << c_number(t.x.back()) << "] */\n";
  s << "static const " << real << " " << f << "_x[" << n + 1 << "] = {";
  for (int i = 0; i <= n; ++i) s << (i ? ", " : "") << c_number(t.x[i]);
  s << "};\n";
  s << "static const " << real << " " << f << "_c[" << n * w << "] = {";
  for (int i = 0; i < n * w; ++i) s << (i ? ", " : "") << c_number(t.c[i]);
  s << "};\n";
  s << "static " << real << " " << f << "(" << real << " v)\n{\n";
  s << "  const " << real << " *c;\n  " << real << " d;\n  int lo = 0, hi = " << n
    << ", it, mid;\n";
  const std::string x0 = f + "_x[0]", xn = f + "_x[" + std::to_string(n) + "]";
  if (t.outside == sym::Outside::Clamp)
    s << "  if (v < " << x0 << ") v = " << x0 << ";\n  else if (v > " << xn << ") v = " << xn << ";\n";
  else if (t.outside == sym::Outside::Zero)
    s << "  if (v < " << x0 << " || v > " << xn << ") return 0.0;\n";
  s << "  /* " << f << "_x[lo] <= v < " << f << "_x[hi]; a NaN ends in the last segment */\n"
    << "  for (it = 0; it < " << cap << " && hi - lo > 1; ++it) {\n"
    << "    mid = (lo + hi) / 2;\n"
    << "    if (v < " << f << "_x[mid]) hi = mid;\n    else lo = mid;\n  }\n";
  s << "  d = v - " << f << "_x[lo];\n  c = " << f << "_c + " << w << " * lo;\n";
  std::string horner = "c[" + std::to_string(t.degree) + "]";
  for (int k = t.degree - 1; k >= 0; --k)
    horner = "c[" + std::to_string(k) + "] + d * (" + horner + ")";
  if (t.degree == 0) s << "  (void)d;\n";
  s << "  return " << horner << ";\n}\n#endif\n";
  return s.str();
}

}  // namespace rtigen::emit
