// The built-in registry of rtigen-sim: every generated model and solver linked into it.
//
// The lists come from runtime/sim/CMakeLists.txt (RTIGEN_SIM_MODELS and, per model,
// RTIGEN_SIM_SOLVERS_<model>), which writes them as X-macro lines into
// sim_registry_entries.inc:
//   RTIGEN_SIM_MODEL(pendulum)          -> "pendulum"  -> pendulum_model_interface()
//   RTIGEN_SIM_SOLVER(pendulum_swingup) -> "pendulum_swingup" -> pendulum_swingup_interface()
// Adding a solver: its name in RTIGEN_SIM_SOLVERS_<model>.
#include "registry.hpp"

extern "C" {
#define RTIGEN_SIM_MODEL(name) const struct rtigen_model_interface* name##_model_interface(void);
#define RTIGEN_SIM_SOLVER(name) const struct rtigen_solver_interface* name##_interface(void);
#include "sim_registry_entries.inc"
#undef RTIGEN_SIM_MODEL
#undef RTIGEN_SIM_SOLVER
}

// The solver extras and the models' output functions (see CMakeLists.txt), through the
// generated headers.
#include "sim_registry_extras.inc"

namespace rtigen::sim {

const Registry& builtin_registry() {
  static const Registry r = [] {
    Registry reg;
#define RTIGEN_SIM_MODEL(name) reg.models[#name] = &name##_model_interface;
#define RTIGEN_SIM_SOLVER(name) reg.solvers[#name] = &name##_interface;
#include "sim_registry_entries.inc"
#undef RTIGEN_SIM_MODEL
#undef RTIGEN_SIM_SOLVER
    add_extras(reg);
    return reg;
  }();
  return r;
}

}  // namespace rtigen::sim
