#pragma once
// Hand-written solvers behind rtigen_solver_interface, for testing the closed loop before
// (and independently of) the generated ones. Every call is appended to fake_calls().
#include <string>
#include <vector>

#include "registry.hpp"
#include "rtigen_interface.h"

namespace simtest {

struct Call {
  std::string what;          // "ctrl.prepare", "est.feedback", ...
  std::vector<double> y;     // feedback's input
  std::vector<double> u_applied;  // feedback's u_applied (MHE)
};
std::vector<Call>& fake_calls();

// NMPC stand-in for sim_oscillator (nx 2, nu 1, ny 3, nyN 2, N 10): u = -kp*(q - qref) - kd*dq
// with qref = yref[0] of stage 0. Feedback returns 1 ("nan_u") and a NaN control when
// fake_nan_at() equals the call's index.
const rtigen_solver_interface* fake_nmpc_interface();
// MHE stand-in (nx 2, nu 1, ny 2): returns the measurement as the estimate.
const rtigen_solver_interface* fake_mhe_interface();
// An NMPC whose init fails.
const rtigen_solver_interface* fake_broken_interface();
int& fake_nan_at();
// The built-in registry plus the test models (sim_oscillator, sim_spatial) and the fakes.
const rtigen::sim::Registry& test_registry();

}  // namespace simtest
