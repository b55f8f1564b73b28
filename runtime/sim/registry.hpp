#pragma once
// Names -> generated C interface tables (rtigen_interface.h). The simulator core takes a
// Registry as an argument, so tests can run it on hand-written models; the built-in one
// (builtin_registry(), in the rtigen_sim_registry library) lists the generated models and
// solvers linked into rtigen-sim (see registry.cpp and runtime/sim/CMakeLists.txt).
#include <map>
#include <string>

#include "rtigen_interface.h"

namespace rtigen::sim {

using ModelInterfaceFn = const rtigen_model_interface* (*)(void);
using SolverInterfaceFn = const rtigen_solver_interface* (*)(void);

// A model's output function (generated <model>_<output> in <model>_model.h).
struct OutputFn {
  int ny = 0;
  void (*f)(const double* x, const double* u, const double* p, double* y) = nullptr;
};

// What a solver offers beyond rtigen_interface.h (null when unknown): its control guess
// (nv = controls + slacks per stage, the values set_control_guess copies), and the QP's
// cap on active-set changes per solve.
struct SolverExtras {
  int nv = 0;
  int (*set_control_guess)(void* solver, int stage, const double* u) = nullptr;
  const double* (*get_control)(const void* solver, int stage) = nullptr;
  int (*set_max_qp_iterations)(void* solver, int n) = nullptr;
  // An integer control by outer convexification (docs/dsl.md): its multipliers are the
  // controls first .. first + count - 1 (value lo + k for entry k); round_integer is the
  // generated <p>_round_integer, its rounding state kept by the caller in last / since
  // (-1 / 0: nothing applied yet). Null / count 0: the solver has none.
  int integer_first = 0, integer_count = 0, integer_lo = 0, integer_dwell = 0;
  int (*round_integer)(void* solver, long* last, long* since, int* value, double* gap) = nullptr;
};

struct Registry {
  std::map<std::string, ModelInterfaceFn> models;    // model name (e.g. "pendulum")
  std::map<std::string, SolverInterfaceFn> solvers;  // solver name (e.g. "pendulum_swingup")
  std::map<std::string, std::map<std::string, OutputFn>> outputs;  // model -> output name
  std::map<std::string, SolverExtras> extras;                      // solver name

  const rtigen_model_interface* model(const std::string& name) const;    // null if unknown
  const rtigen_solver_interface* solver(const std::string& name) const;  // null if unknown
  std::string model_names() const;   // "a, b, c" for messages
  std::string solver_names() const;
};

// The generated models and solvers linked into rtigen-sim.
const Registry& builtin_registry();

}  // namespace rtigen::sim
