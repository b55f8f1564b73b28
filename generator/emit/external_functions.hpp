#pragma once
// The C of external functions (`external f(a, b) -> n from "f.c"`): the user's
// prototypes and the wrappers the generated expressions call (one value each).
#include <string>

#include "symbolic/graph.hpp"

namespace rtigen::emit {

// prefix_ext_<name>(a0, .., j) (output j) or prefix_ext_<name>_jac(a0, .., k) (Jacobian
// entry k, column-major nout x nargs).
std::string external_wrapper_name(const std::string& prefix, const sym::ExternalFn& f, bool jac);

// The user's prototype and the wrapper, guarded so that a unit defines each once.
std::string external_wrapper(const std::string& prefix, const std::string& real,
                             const sym::ExternalFn& f, bool jac);

}  // namespace rtigen::emit
