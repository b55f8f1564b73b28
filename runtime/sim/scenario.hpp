#pragma once
// A closed-loop scenario, as read from a TOML file (schema: runtime/sim/README.md).
//
// load_scenario() checks syntax, types and the keys it knows (an unknown key is an error,
// so a typo never silently falls back to a default); check_scenario() (scenario_check.hpp)
// then checks the sizes against the model and solvers the names resolve to.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rtigen::sim {

// Every error in a scenario file: the message starts with "FILE:LINE: [table] key: " (the
// line when known), e.g. "scenarios/x.toml:7: [initial] x: expected an array of numbers".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A piecewise-constant parameter profile: value[i] holds for at[i] <= over < at[i+1]
// (value[0] also before at[0], the last value after the last breakpoint).
struct ParamProfile {
  std::string name;   // a parameter of the plant model
  std::string over;   // "t" (time) or the model's independent variable (e.g. "s")
  std::vector<double> at;
  std::vector<double> value;
  double value_at(double where) const;
};

// An obstacle as a band a state must keep out of, over an interval of `over`: the state
// must stay >= lower (pass above/left) or <= upper (pass below/right) for from <= over <= to.
struct Obstacle {
  std::string name;
  std::string state;  // a state of the plant model, e.g. "ey"
  std::string over;   // "t" or the independent variable
  double from = 0.0, to = 0.0;
  std::optional<double> lower, upper;
  // The controller's path constraint (index in its set_constraint_bounds order) that
  // carries this obstacle: on every stage whose interval [s + k ds, s + (k+1) ds] meets
  // [from, to], its lower / upper bound becomes `lower` / `upper`. -1: not passed on.
  int constraint = -1;
  // The obstacle's own lateral extent [lo, hi] in the state's units (plots, reports;
  // the criterion and the controller use lower / upper). Empty: not given.
  std::vector<double> extent;
};

// A named group of estimator states, for the RMS estimation error per group.
struct EstimateGroup {
  std::string name;
  std::vector<std::string> states;
};

// An injected fault ([[fault]]): from sample `start` on, for `samples` samples, a signal
// between the plant and the solvers is corrupted (after noise and dropout):
//   kind "zero_frame": every entry of the channel is 0 (a dropped CAN frame read as zeros)
//        "value":      one entry (`index` or `name`) is `value` (a glitch: 50 m of GPS)
//        "offset":     one entry gets `value` added (a sensor bias)
//        "stale":      the channel holds its value of the sample before `start` (a frozen
//                      sensor)
//   channel "measurement": the estimator's y (without an estimator: the controller's
//           measured state), "u_applied": the control the estimator is told was applied,
//           "x0": the controller's initial state (the estimate it gets).
struct Fault {
  std::string kind, channel;
  int index = -1;            // the entry (value, offset); -1: given by name, or all
  std::string name;          // the entry by name (resolved by check_scenario)
  double value = 0.0;        // may be NaN or +-inf: that is a fault too
  long start = 0;            // the first sample (from `start`, or `time` / sample_time)
  long samples = 1;
  std::string key;           // "fault K", for messages
};

struct SuccessCriteria {
  std::vector<double> target;     // nx values; empty: no state criterion
  std::vector<double> tolerance;  // nx values (>= 0)
  std::optional<double> after;    // if set: the error must hold for every sample with t >= after
  std::vector<std::string> wrap;  // angle states whose error is wrapped to (-pi, pi]
  std::optional<double> max_control_violation;  // default 1e-9 when [limits] u bounds exist
  std::optional<double> max_state_violation;    // only checked when given
  bool obstacles = true;                        // every obstacle must be cleared
  // Estimation of a profiled parameter (e.g. friction mu, a state of the estimator):
  // the distance after each jump until |estimate - truth| <= settle_tolerance.
  double settle_tolerance = 0.05;
  std::optional<double> max_settle_distance;    // criterion, when given
  // A state that must come within reach_tolerance of reach_value by the time reach_within
  // [s] (a speed target reached after a start from rest); empty: no such criterion.
  std::string reach_state;
  double reach_value = 0.0, reach_tolerance = 0.0;
  std::optional<double> reach_within;
};

// [integer]: a controller with an integer control (docs/dsl.md, outer convexification)
// rounds its plan after every feedback; this table names a model output with one entry
// per integer value (the engine speed in each gear) whose entry of the applied value is
// logged and bounded (lower / upper, checked on every plant substep).
struct IntegerSpec {
  std::string output;            // a registry output of the model; empty: none
  std::optional<double> lower, upper;
  double max_violation = 0.0;    // the criterion's tolerance on the bounds
};

struct Scenario {
  std::string file;  // the path it was read from (for messages)
  // [scenario]
  std::string name, model, controller, estimator;  // controller "none": open loop; estimator "": none
  double sample_time = 0.0;  // [s], always time, also for spatial models
  double duration = 0.0;     // [s]
  int substeps = 10;         // RK4 steps of the plant per sample
  std::uint64_t seed = 0;
  int threads = 1;
  // the solvers' QP cap on active-set changes per solve (set_max_qp_iterations); 0: each
  // solver's own (its file's `qp max_iterations`)
  int max_qp_iterations = 0;
  // [initial]
  std::vector<double> x0;           // nx
  std::vector<double> u0;           // nu; default zeros: the control "applied before" sample 0
  std::vector<double> xhat0;        // the estimator's initial guess; default x0 (unused now)
  double independent0 = 0.0;        // initial value of the independent variable (spatial)
  // [reference]
  std::vector<double> yref;         // controller ny, the same on every stage
  std::vector<double> yref_terminal;  // controller nyN
  // [params] name = value (plant parameters; others default to 0), [[param_profile]]
  std::vector<std::pair<std::string, double>> params;
  std::vector<ParamProfile> param_profiles;
  // [noise]
  std::vector<double> actuator_sigma;  // nu, empty: none
  std::vector<double> sensor_sigma;    // nx (no estimator) or the measured states (estimator)
  // the probability that a sample's measurement does not arrive: the estimator (or the
  // controller, without one) then gets the last one that did again (its input buffer);
  // drawn every sample from its own stream of the seed
  double dropout = 0.0;
  // [measurement]: which states the estimator measures (empty: all)
  std::vector<std::string> measured_states;
  // ... or the named output functions of a model (registry outputs, e.g. "imu"), in this
  // order, evaluated on the plant's state (the measurement model's states and parameters
  // are matched by name from the plant's states, then the plant's parameters)
  std::vector<std::string> measured_outputs;
  std::string measurement_model;    // default: the estimator's model
  // [scenario] params_from_estimate: controller parameters that take the estimator's
  // state of the same name (e.g. "mu") after every estimator feedback
  std::vector<std::string> params_from_estimate;
  // [limits] constraint_lower / constraint_upper: the controller's path-constraint bounds
  // on every stage (nh values, its header's order), before obstacles are applied
  std::vector<double> constraint_lower, constraint_upper;
  // [[estimate_group]]
  std::vector<EstimateGroup> estimate_groups;
  // [limits]
  std::vector<double> u_lower, u_upper, x_lower, x_upper;  // empty: none
  // [[obstacle]]
  std::vector<Obstacle> obstacles;
  // [[fault]]
  std::vector<Fault> faults;
  // [success]
  SuccessCriteria success;
  // [integer]
  IntegerSpec integer;

  // "table.key" -> line in the file, for messages of later checks; or the --set that
  // gave the value ("--set KEY=VALUE").
  std::map<std::string, int> lines;
  std::map<std::string, std::string> set_by;
  // The command line's --set KEY=VALUE, in order (scenario_overrides.hpp), and the
  // scenario as run: the file's text, or with overrides the changed table as TOML.
  std::vector<std::string> overrides;
  std::string as_run;
  // "FILE:LINE: [table] key: " for a key ("table.key").
  std::string where(const std::string& key) const;
  long samples() const;  // round(duration / sample_time)
};

// Reads and checks a scenario file, after the overrides ("KEY=VALUE", as --set) are
// applied to its table. Throws ScenarioError (never anything else).
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from text (file is used for messages only).
Scenario parse_scenario(const std::string& text, const std::string& file,
                        const std::vector<std::string>& overrides = {});

}  // namespace rtigen::sim
