#pragma once
// The function library of the language: smooth built-ins (each maps to graph
// operations) and the non-smooth functions users reach for, which are refused with the
// smooth stand-in to use (they are still allowed on constants, where they are exact).
#include <string>
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::dsl {

struct Builtin {
  enum class Kind { Unary, Atan2, Sabs, Smax, Smin, Sum };
  const char* name;
  int arity;
  Kind kind;
  sym::Op op;  // Unary
};

struct NonSmooth {
  const char* name;
  int arity;
  const char* advice;                // "use sabs(x, eps)"
  double (*fold)(const double* args);  // the exact value for constant arguments
};

const Builtin* find_builtin(const std::string& name);
// The built-in applied to scalar arguments (args.size() == b.arity; not Sum), written
// out in graph operations, so every block kind expands sabs/smax/smin the same way.
sym::Expr apply_builtin(sym::Graph& g, const Builtin& b, const std::vector<sym::Expr>& args);
const NonSmooth* find_nonsmooth(const std::string& name);
// A built-in function or constant name (cannot be redefined).
bool is_builtin_name(const std::string& name);
// Every built-in function name, the smooth ones first (for "did you mean").
std::vector<std::string> builtin_function_names();

}  // namespace rtigen::dsl
