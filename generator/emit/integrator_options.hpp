#pragma once
// What the shooting integrator is: the method (its Butcher tableau), steps per
// interval, Newton iterations, the interval length, the number of intervals of the
// multiple-shooting call and OpenMP. Until the DSL's `integrator` statement exists,
// these come from the generator's command line (--integrator, --steps, --newton,
// --interval, --intervals, --no-openmp).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/precision.hpp"

namespace rtigen::emit {

enum class IntegratorMethod {
  GaussLegendre1,  // gl1: implicit midpoint, order 2 (the paper's method)
  GaussLegendre2,  // gl2: order 4
  RadauIIA3,       // radau3: order 5, L-stable (stiff models)
  RK4,             // rk4: classical explicit, order 4
};

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::GaussLegendre1;
  int steps = 1;                 // integration steps per shooting interval
  int newton = 2;                // Newton iterations per step (implicit methods)
  double interval_length = 0.1;  // in the model's independent variable (time, or s)
  int intervals = 20;            // N of the multiple-shooting call
  bool openmp = true;            // emit the (#ifdef _OPENMP) parallel loop over intervals
  bool reuse_lu = true;          // warm calls start Newton with the previous call's
                                 // factorisation (one LU fewer per interval)
  bool param_sens = true;        // sensitivities with respect to the parameters too
                                 // (an OCP solver, whose parameters are data, needs none)
  model::Precision precision = model::Precision::Double;  // the model's real type
};

// "gl1", "gl2", "radau3", "rk4" (and the inverse).
std::optional<IntegratorMethod> parse_integrator_method(std::string_view name);
const char* integrator_method_name(IntegratorMethod m);

// Throws std::invalid_argument (with the offending option named) for steps < 1,
// newton < 1 with an implicit method, intervals < 1, a non-positive or non-finite
// interval length.
void validate(const IntegratorOptions& o);

struct ButcherTableau {
  int stages = 0;
  int order = 0;
  bool is_explicit = false;
  std::vector<double> A;  // stages x stages, row-major
  std::vector<double> b, c;
};
ButcherTableau butcher_tableau(IntegratorMethod m);

// Operations of one shooting interval in a warm call (the steady state of RTI),
// counted from the same loops the kernel runs (model evaluations are counted as calls;
// their own cost is the model emitter's). With reuse_lu a cold call adds one LU and
// turns s f calls into f_jac calls.
struct IntegratorCost {
  long f_calls = 0;          // evaluations of f
  long f_jac_calls = 0;      // evaluations of f and its Jacobians
  long lu_factorizations = 0;
  long linalg_flops = 0;     // every other add, mul, div of the integrator itself
  long model_ops = 0;        // f_calls * ops(f) + f_jac_calls * ops(f_jac), when known
  long total_ops() const { return linalg_flops + model_ops; }
};
// nx, nu, np: the model's sizes. sens: with sensitivities. f_ops / f_jac_ops: the
// model functions' operation counts per call (0 when unknown).
// nq: quadrature states, outside the Newton system of implicit methods
IntegratorCost integrator_cost(const IntegratorOptions& o, int nx, int nu, int np, bool sens,
                               long f_ops = 0, long f_jac_ops = 0, int nq = 0);

}  // namespace rtigen::emit
