#pragma once
// Emits one C89 function that evaluates a set of DAG expressions: every node that is
// needed is computed once into a named temporary (common subexpressions shared),
// constant outputs are written directly, structural zeros can be skipped, numbers are
// printed exactly (%.17g). The same printer serves model functions, Jacobians and
// everything else the solvers evaluate.
#include <string>
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::emit {

struct OpCount {
  long add = 0, mul = 0, div = 0, fun = 0;  // fun: sin, exp, sqrt, pow, ...
  long total() const { return add + mul + div + fun; }
};

struct CArg {
  std::string name;              // C parameter name
  std::vector<sym::Expr> vars;   // element k of the array is the Var node vars[k]
};

struct COut {
  std::string name;                 // C parameter name
  std::vector<sym::Expr> values;    // element k of the array
  bool skip_zeros = false;          // true: entries that are the constant 0 are not written
                                    // (the caller keeps them zero), false: written as 0
};

struct CFunction {
  std::string name;       // full C name, already prefixed
  std::string comment;    // one line above the function, may be empty
  bool is_static = false; // static linkage (internal to a generated translation unit)
  std::vector<CArg> inputs;
  std::vector<COut> outputs;
};

struct EmittedFunction {
  std::string prototype;  // "void name(const pref_real *x, ..., pref_real *out)"
  std::string code;       // the definition
  OpCount ops;            // operations executed per call
};

// `real` is the C type name of reals (e.g. "pendulum_real"). Math functions are called
// through macros the caller's preamble defines: <PREFIX>_SIN etc. are not used; plain
// <math.h> names are emitted (sin, cos, ...), and the single-precision switch is done in
// the generated header by mapping real to float and the functions to their f-variants.
EmittedFunction emit_c_function(const sym::Graph& g, const CFunction& f, const std::string& real);

}  // namespace rtigen::emit
