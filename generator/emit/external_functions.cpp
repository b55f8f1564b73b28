#include "emit/external_functions.hpp"

#include <cctype>
#include <sstream>

namespace rtigen::emit {

std::string external_prototype(const sym::ExternalFn& f, const std::string& real, bool jac) {
  const std::string user = f.name + (jac ? "_jac" : "");  // f.name: the model's prefix included
  std::string guard = real + "_DECLARES_" + user;
  for (char& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  std::ostringstream s;
  s << "#ifndef " << guard << "\n#define " << guard << "\n/* the user's "
    << (jac ? "Jacobian of " + f.name + ": out[" + std::to_string(f.nout * f.nargs) +
                  "], column-major " + std::to_string(f.nout) + " x " + std::to_string(f.nargs)
            : "external function: out[" + std::to_string(f.nout) + "]")
    << " from in[" << f.nargs << "] */\nvoid " << user << "(const " << real << " *in, " << real
    << " *out);\n#endif\n";
  return s.str();
}

}  // namespace rtigen::emit
