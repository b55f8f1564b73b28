#pragma once
// A controller with an integer control by outer convexification (docs/dsl.md, "Integer
// controls by outer convexification"): after every feedback the loop rounds the plan's
// relaxed multipliers with the generated <p>_round_integer (sum-up rounding with the
// minimum dwell), applies the rounded value's unit vector to the plant (which simulates
// the convexified model, so it sees exactly one value's dynamics), and logs the value,
// the relaxed multipliers of the first interval, the integrality gap, the fraction of the
// horizon whose multipliers are bang-bang, and ([integer] output) the entry of a per-value
// output for the applied value (the engine speed in the applied gear) against its bounds
// on every plant substep.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "registry.hpp"
#include "scenario.hpp"

namespace rtigen::sim {

struct Setup;

struct IntegerLog {
  int count = 0, lo = 0, dwell = 0, first = 0;  // count 0: no integer control
  std::string name;                   // the multipliers' name stem ("w_gear")
  std::vector<int> value;             // per sample: the value applied (lo + index)
  std::vector<double> w;              // per sample, count entries: the relaxed multipliers
                                      // of the first interval, before rounding
  std::vector<double> gap;            // per sample: the rounded horizon's integrality gap
  std::vector<double> bangbang;       // per sample: the fraction of the horizon's intervals
                                      // whose multipliers are all within 1e-3 of 0 or 1
  std::vector<int> status;            // per sample: round_integer's return value
  bool has_output = false;            // [integer] output
  std::vector<double> output;         // per sample: the applied value's entry
  // over every plant substep: the applied value's entry, its extremes and its largest
  // violation of [integer] lower / upper (0: none)
  double output_max = -std::numeric_limits<double>::infinity();
  double output_min = std::numeric_limits<double>::infinity();
  double max_violation = 0.0;
};

class IntegerRounding {
 public:
  IntegerRounding(const Scenario& sc, const Setup& st, int horizon_intervals,
                  const std::vector<std::string>& plant_control_names);
  bool active() const { return extras_.round_integer != nullptr; }
  // After feedback: round the plan, write the applied value's unit vector into the
  // controller's control u (nu entries, the multipliers among them), log.
  void round(void* solver, double* u);
  // Every plant substep: the per-value output's applied entry against its bounds.
  void observe(const double* x, const double* u, const double* p);
  // The output's entry at the start of the sample (logged per sample).
  void sample(const double* x, const double* u, const double* p);
  IntegerLog log;

 private:
  double entry(const double* x, const double* u, const double* p);
  SolverExtras extras_;
  OutputFn output_;
  std::optional<double> lower_, upper_;
  int N_ = 0;
  long last_ = -1, since_ = 0;
  std::vector<double> y_;
};

}  // namespace rtigen::sim
