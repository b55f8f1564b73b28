#pragma once
// The C of external functions (`external f(a, b) -> n from "f.c"`): the prototypes of the
// user's functions that the generated code calls (c_function.cpp emits the calls).
#include <string>

#include "symbolic/graph.hpp"

namespace rtigen::emit {

// `void <name>(const real *in, real *out);` (jac: <name>_jac with jac[nout * nargs],
// column-major), guarded so that a unit declares each once.
std::string external_prototype(const sym::ExternalFn& f, const std::string& real, bool jac);

}  // namespace rtigen::emit
