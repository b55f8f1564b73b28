#pragma once
// The fixed-step loop, in the order an ECU runs a real-time iteration each sample k:
//
//   estimator.prepare()   controller.prepare()      (before the measurement arrives)
//   y_k = measured plant states + sensor noise
//   xhat_k = estimator.feedback(y_k, u_{k-1})         (or xhat_k = x_k + sensor noise)
//   u_k = controller.feedback(xhat_k)                 (open loop: u_k = [initial] u)
//   the plant integrates [t_k, t_k + Ts] with u_k + actuator noise
//   estimator.shift()     controller.shift()
//
// Every phase is timed with std::chrono::steady_clock (ns), per sample. A control that is
// not finite is not applied: the previous one is held (counted in RunLog::held). A plant
// state that is no longer finite ends the run early (RunLog::aborted).
//
// An estimator failure is an estimator failure: when the estimator's status is not a
// usable one (code 0, SOLVED, or "qp_iteration_limit"; the generated solvers' contract;
// an MHE's "implausible_input" too: it refused the faulty entries and wrote the step's
// estimate from the rest) or its estimate is not finite, the controller gets the last estimate it was given,
// propagated over the sample by the estimator's model (RK4, `substeps` steps) with the
// control applied (held, when the estimator's model is not registered); counted in
// RunLog::propagated. A controller status that is not usable means its control is the
// solver's fallback (RunLog::fallback_controls). [[fault]] tables corrupt the measurement,
// the estimator's u_applied or the controller's x0 (faults.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "integer_control.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"

namespace rtigen::sim {

enum Phase : int {
  kEstPrepare,
  kEstFeedback,
  kEstShift,
  kCtrlPrepare,
  kCtrlFeedback,
  kCtrlShift,
  kPlant,
  kPhaseCount
};
const char* phase_name(int phase);  // "estimator_prepare", ..., "plant"

struct RunOptions {
  std::uint64_t seed = 0;
  int threads = 1;
  long samples = 0;     // the number of samples to run
  bool timing = true;   // false: the log and summary leave out every wall-clock figure
                        // (--no-timing), so a run is a function of its inputs alone
  // Called after every sample with the samples done and the total, and the plant's
  // independent variable (or time); returns false to stop the run (a signal arrived).
  std::function<bool(long done, long total, double where)> progress;
  bool paced = false;   // each sample starts at its tick of the wall clock (k Ts), as an
                        // ECU's loop does, rather than when the one before ends: the
                        // solvers' threads idle between samples
};
// The scenario's values, with the CLI's overrides (negative: not given).
RunOptions run_options(const Scenario& sc, long long seed = -1, int threads = -1, long samples = -1);

struct SolverCall {
  int prepare_status = 0;  // the prepare call's return value
  int status = 0;      // the feedback call's return value
  int qp_status = 0;   // get_stats
  int qp_iterations = 0;
  double kkt = 0.0;
};

// One row per sample, flat arrays (row k: [k*n, (k+1)*n)).
struct RunLog {
  int nx = 0, nu = 0, nxhat = 0;  // nxhat = 0 without estimator
  bool spatial = false;
  std::vector<std::string> state_names, control_names, estimate_names;
  std::vector<double> t, independent;  // at the start of the sample
  std::vector<double> x;               // the true plant state at t_k
  std::vector<double> u;               // commanded (the controller's output, plant controls)
  std::vector<double> u_applied;       // with actuator noise
  std::vector<double> xhat;            // the estimate (estimator only)
  std::vector<double> truth;           // per estimate entry: the true value (NaN: none)
  std::vector<double> slack;           // the controller's largest stage-0 slack (NaN: none)
  // per obstacle, over every plant substep inside [from, to]: the smallest distance of the
  // state to its bound (negative: violated), NaN if never inside
  std::vector<double> obstacle_clearance;
  std::vector<SolverCall> ctrl, est;
  std::array<std::vector<std::int64_t>, kPhaseCount> ns;  // per phase, per sample
  std::vector<double> final_x;         // after the last sample
  double final_t = 0.0, final_independent = 0.0;
  long samples = 0;                    // completed samples
  long held = 0;                       // samples where a non-finite u was not applied
  long propagated = 0;                 // samples whose estimate was the model's propagation
  long fallback_controls = 0;          // samples whose control was the solver's fallback
  long faulted_samples = 0;            // samples with a [[fault]] active
  std::vector<int> est_propagated, ctrl_fallback, faulted;  // per sample (0 / 1)
  std::vector<int> dropped;            // per sample, with [noise] dropout: 1 if the
                                       // measurement was lost (the last one held)
  bool stopped = false;                // the progress callback stopped the run
  bool aborted = false;
  std::string abort_reason;
  std::string ctrl_init_error, est_init_error;
  std::vector<std::string> ctrl_status_names, est_status_names;  // feedback, per sample
  std::vector<std::string> ctrl_prepare_names, est_prepare_names;  // prepare, per sample
  IntegerLog integer;                  // a controller with an integer control (count > 0)
};

// Throws std::runtime_error when a solver cannot be set up (init fails).
RunLog run_closed_loop(const Scenario& sc, const Setup& setup, const RunOptions& opt);

}  // namespace rtigen::sim
