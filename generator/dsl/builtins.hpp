#pragma once
// The function library of the language: smooth built-ins (each maps to graph
// operations) and the non-smooth functions users reach for, which are refused with the
// smooth stand-in to use (they are still allowed on constants, where they are exact).
#include <string>
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::dsl {

struct Builtin {
  enum class Kind { Unary, Atan2, Sabs, Smax, Smin, Sum, Abs, Min, Max, If };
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
// if(l OP r, a, b) for a comparison OP ('<', '>', 'l' for <=, 'g' for >=): a Select
// node on the difference of the two sides.
sym::Expr apply_if(sym::Graph& g, char op, sym::Expr l, sym::Expr r, sym::Expr a, sym::Expr b);
// '<' ... as the comparison is written ("<=" for 'l'), "" if `op` is none.
std::string comparison_spelling(char op);
const NonSmooth* find_nonsmooth(const std::string& name);
// A built-in function or constant name (cannot be redefined).
bool is_builtin_name(const std::string& name);
// Every built-in function name, the smooth ones first (for "did you mean").
std::vector<std::string> builtin_function_names();

}  // namespace rtigen::dsl
