#pragma once
// Resolves a scenario's names against a Registry and checks every size, giving the
// index maps the closed loop needs. Throws ScenarioError ("FILE:LINE: [table] key: ...").
//
// Signals between plant, estimator and controller are matched by name when the solver's
// model (rtigen_solver_interface::model) is in the registry, otherwise by position (and
// then the sizes must agree):
//   controller x0[i]   <- the estimate (or the measured plant state) of the same name
//   plant u[j]         <- the controller's control of the same name (extra controller
//                         controls, e.g. obstacle slacks, are not applied)
//   estimator u[j]     <- the applied plant control of the same name, 0 for the others
//                         (e.g. the friction rate u_mu of the vehicle MHE)
#include <vector>

#include "registry.hpp"
#include "scenario.hpp"

namespace rtigen::sim {

struct Setup {
  const rtigen_model_interface* model = nullptr;        // the plant
  const rtigen_solver_interface* controller = nullptr;  // null: open loop ("none")
  const rtigen_solver_interface* estimator = nullptr;   // null: none
  std::vector<double> plant_params;        // np of the plant: [params], 0 otherwise
  std::vector<int> profile_param;          // per [[param_profile]]: plant parameter index
  std::vector<int> measured;               // estimator: the measured plant states
  std::vector<int> ctrl_x_from;            // controller nx: index into the estimate vector
  std::vector<int> plant_u_from;           // plant nu: index into the controller's u
  std::vector<int> est_u_from;             // estimator nu: plant control index, -1 for 0
  std::vector<double> ctrl_params;         // controller np, from [params] by name (or 0)
  std::vector<int> obstacle_state;         // per obstacle: plant state index
  std::vector<int> wrap;                   // plant state indices whose error is wrapped
  int estimate_size = 0;                   // estimator nx, or plant nx without estimator
  std::vector<std::string> estimate_names; // names of the estimate vector's entries

  // Measurements through a model's output functions ([measurement] outputs).
  const rtigen_model_interface* meas_model = nullptr;
  std::vector<OutputFn> meas_outputs;
  std::vector<int> meas_x_from;   // meas model nx: >= 0 plant state, <= -2 plant param -(i+2), -1: 0
  std::vector<int> meas_u_from;   // meas model nu: plant control index, -1: 0
  std::vector<int> meas_p_from;   // meas model np: plant param index, -1: 0
  int measurement_size = 0;       // the estimator's y
  // Parameters of the solvers per stage: plant param index (constant or profile, evaluated
  // at the stage's position), or -1 (the [params] value); controller params that come
  // from the estimate: index into the estimate vector, -1 otherwise.
  std::vector<int> ctrl_p_plant, ctrl_p_from_est, est_p_plant;
  // Truth of each estimate entry: >= 0 plant state, <= -2 plant param -(i+2), -1 none.
  std::vector<int> est_truth;
  std::vector<std::vector<int>> group_index;  // per [[estimate_group]]: estimate indices
  SolverExtras ctrl_extras, est_extras;        // zeros when the registry has none
  const rtigen_model_interface* est_model = nullptr;  // the estimator's model, if registered
  // The entries of the measurement (the estimator's y, or the measured plant state
  // without one): state names, or "output[i]" ("output" for a one-value output).
  std::vector<std::string> measurement_names;
  std::vector<int> fault_entry;  // per [[fault]]: the entry it corrupts, -1: all
  std::vector<std::string> fault_entry_name;  // ... its name ("all")
  // [integer] output (the controller has an integer control): the model's output with one
  // entry per integer value; [success] reach_state: its plant state index (-1: none).
  OutputFn integer_output;
  int reach_state = -1;
};

Setup check_scenario(const Scenario& sc, const Registry& reg);

}  // namespace rtigen::sim
