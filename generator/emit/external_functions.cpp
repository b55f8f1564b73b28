#include "emit/external_functions.hpp"

#include <cctype>
#include <sstream>

namespace rtigen::emit {

std::string external_wrapper_name(const std::string& prefix, const sym::ExternalFn& f, bool jac) {
  return prefix + "_ext_" + f.name + (jac ? "_jac" : "");
}

std::string external_wrapper(const std::string& prefix, const std::string& real,
                             const sym::ExternalFn& f, bool jac) {
  const std::string w = external_wrapper_name(prefix, f, jac);
  const std::string user = f.name + (jac ? "_jac" : "");  // f.name: the model's prefix included
  const int n = jac ? f.nout * f.nargs : f.nout;
  std::string guard = w;
  for (char& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  std::ostringstream s;
  s << "#ifndef " << guard << "\n#define " << guard << "\n"
    << "/* the user's " << (jac ? "Jacobian of " + f.name + " (" + std::to_string(f.nout) + " x " +
                                      std::to_string(f.nargs) + ", column-major)"
                                : "external function (" + std::to_string(f.nout) + " outputs)")
    << ", and entry k of it at the arguments: one call per entry read */\n"
    << "void " << user << "(const " << real << " *in, " << real << " *out);\n"
    << "static " << real << " " << w << "(";
  for (int i = 0; i < f.nargs; ++i) s << real << " a" << i << ", ";
  s << "int k)\n{\n  " << real << " in[" << f.nargs << "], out[" << n << "];\n";
  for (int i = 0; i < f.nargs; ++i) s << "  in[" << i << "] = a" << i << ";\n";
  s << "  " << user << "(in, out);\n  return out[k];\n}\n#endif\n";
  return s.str();
}

}  // namespace rtigen::emit
