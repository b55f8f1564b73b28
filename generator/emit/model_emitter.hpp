#pragma once
// Emits a model's functions (f, its Jacobians, the outputs and their Jacobians) as C89,
// for the standalone `<m>_model.{h,c}` unit and, with static linkage, inside other
// generated units (integrators, solvers) that carry their own prefix.
#include <string>
#include <vector>

#include "emit/c_function.hpp"
#include "model/model.hpp"

namespace rtigen::emit {

struct EmittedModelFunctions {
  std::string declarations;  // prototypes (for a header) or nothing for static functions
  std::string definitions;   // the function bodies (and the CCS pattern tables)
  struct Entry { std::string name; OpCount ops; };
  std::vector<Entry> functions;  // name (full, prefixed) and operation count per call
};

// `prefix` is the lower-case prefix without trailing underscore ("pendulum"); the real
// type is `<prefix>_real`, the int type `<prefix>_int` (declared by the caller's
// preamble). Functions emitted: <prefix>_f, <prefix>_f_jac, and for every output y
// <prefix>_<y>, <prefix>_<y>_jac, with the signatures of docs/generated_c.md.
// With outputs = false only f and f_jac are emitted (what an embedded integrator needs:
// unused static functions would trip -Wunused-function).
EmittedModelFunctions emit_model_functions(const model::Model& m, const std::string& prefix,
                                           bool static_linkage, bool outputs = true);

// The files of a generated unit, in memory: the CLI writes them only once every stage
// has succeeded, so an error leaves no partial output behind.
struct GeneratedFile {
  std::string name;     // file name inside the output folder
  std::string content;
};
struct UnitReport {
  std::vector<EmittedModelFunctions::Entry> functions;
  std::vector<GeneratedFile> files;
};

// <m>_model.h, <m>_model.c and <m>_model_interface.c, in the model's precision (the
// host-side descriptor takes doubles in either).
UnitReport model_unit(const model::Model& m);

// The preamble every generated unit starts with: typedefs <prefix>_real / <prefix>_int
// (double or float, as `precision` says, and int) and the dimension macros <PREFIX>_NX,
// _NU, _NP, _NY_<OUT>.
std::string unit_preamble(const model::Model& m, const std::string& prefix,
                          model::Precision precision);

}  // namespace rtigen::emit
