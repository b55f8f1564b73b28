#pragma once
// Emits the real-time-iteration solver of an `ocp` block: one header <name>.h (the
// whole API and the solver struct), <name>.c (model functions, integrator, QP and RTI
// kernels, all with the solver's prefix and static linkage except the API) and the
// host-side descriptor <name>_interface.c (rtigen_interface.h).
#include <nlohmann/json.hpp>

#include "emit/model_emitter.hpp"
#include "ocp/ocp.hpp"

namespace rtigen::emit {

struct SolverUnit {
  std::vector<GeneratedFile> files;
  nlohmann::json report;  // dimensions, memory, operation counts, options
};

// Throws dsl::Error (with the offending statement's location) for a problem that the
// solver cannot take, e.g. a terminal residual that depends on the controls.
SolverUnit solver_unit(const ocp::Problem& problem);

}  // namespace rtigen::emit
