#pragma once
// Emits the real-time-iteration solver of an `ocp` or `mhe` block: the documented API
// <name>.h, its internals <name>_internal.h (kernel types, the solver struct), <name>.c
// (model functions, integrator, QP and RTI kernels, all with the solver's prefix and
// static linkage except the API), the host-side descriptor <name>_interface.c
// (rtigen_interface.h) and the closed-loop example example_<name>.c.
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
// `source_dir`: the model file's folder; the headers name model lines by their path
// relative to it, under model/ (the kit's copy).
// `max_memory` > 0: a solver whose struct takes more bytes (64-bit host, its precision)
// is refused with an error at the statement that drives its size (memory_guard.hpp),
// before its C is emitted.
SolverUnit solver_unit(const ocp::Problem& problem, const std::string& source_dir = "",
                       long max_memory = 0);

// sizeof the solver struct of `problem` on a 64-bit host in its precision: its layout
// and headers only.
long solver_bytes(const ocp::Problem& problem);

}  // namespace rtigen::emit
