#pragma once
// A model after elaboration: the symbols, their time (or spatial) derivatives and the
// named outputs, all as expressions in one Graph. This is what the DSL front end
// produces and what every emitter consumes.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics/source_location.hpp"
#include "model/precision.hpp"
#include "symbolic/graph.hpp"

namespace rtigen::model {

// The declared range of a state or parameter (`param mu in [0.05, 1.5]`): the values a
// solver accepts for it as an input (a parameter, a measured state).
struct Range {
  double lo = 0.0, hi = 0.0;
  diag::SourceLoc loc;  // the range's opening bracket
};

struct Symbol {
  std::string name;      // "om[2]" for element 2 of a vector declaration
  sym::Expr var;         // the Var node
  diag::SourceLoc loc;    // where it was declared
  std::optional<Range> range;  // states and parameters only
};

struct Output {
  std::string name;
  std::vector<sym::Expr> values;
  diag::SourceLoc loc;
};

// The independent variable of a spatial (or otherwise reparametrised) model: every
// `der` was divided by `rate`, the derivative of this variable with respect to time.
struct Independent {
  std::string name;  // e.g. "s"
  sym::Expr rate;    // e.g. sdot, in terms of states, controls and parameters
  diag::SourceLoc loc;
};

// An integer control treated by partial outer convexification (`control gear in {1..5}
// convexify`, docs/dsl.md): it is not a control of the model; its multipliers
// w_gear[0..n-1] (w_gear[k] for the value lo + k) are, in [0, 1] with sum 1, and the
// dynamics are sum_k w_gear[k] f(x, u, lo + k). Model::gear_outputs still read `value`,
// the Var standing for the value (replaced by each value of the set where an ocp block
// convexifies a bound on them: ocp_convexify.cpp).
struct IntegerControl {
  std::string name;   // "gear"
  int lo = 1, hi = 1;  // the set {lo..hi}
  int first = 0;       // index in Model::controls of w_gear[0]; hi - lo + 1 follow
  int dwell = 0;       // the rounding's minimum dwell in intervals (0: none)
  sym::Expr value;     // the placeholder Var of the integer control itself
  diag::SourceLoc loc;
  int count() const { return hi - lo + 1; }
};

struct Model {
  std::string name;
  diag::SourceLoc loc;
  std::shared_ptr<sym::Graph> graph = std::make_shared<sym::Graph>();
  std::vector<Symbol> states, controls, params;
  std::vector<sym::Expr> xdot;       // one per state, same order; already divided by rate
  std::vector<Output> outputs;       // in declaration order
  // Algebraic states of an index-1 DAE (`algebraic z`, `0 = g(x, z, u, p)`): as many
  // residuals alg as algebraics, dalg/dz nonsingular; xdot, outputs and the OCP's
  // expressions may use them (emit/algebraic.hpp solves z from alg = 0). dz_vars: one
  // Var per entry of dz/dx, dz/du, dz/dp (nz x (nx + nu + np), column-major), the
  // placeholders the total Jacobians are written with. All empty for an ODE.
  std::vector<Symbol> algebraics;
  std::vector<sym::Expr> alg;
  std::vector<diag::SourceLoc> alg_loc;  // each residual's `0 =`
  std::vector<sym::Expr> dz_vars;
  std::optional<Independent> independent;
  // The independent variable used in expressions (t, or s of a spatial model): the last
  // state, its derivative 1, so the integrator's stage values are the interval's start
  // plus each stage's offset and x0's last entry is the current time or position. -1:
  // the model does not use it (and stays autonomous).
  int clock = -1;
  std::map<std::string, int> tables;  // the model's tables: name -> graph table index
  // `external f(a, b) -> n from "f.c"`: the user's C functions, in declaration order
  struct External {
    std::string name, file;  // the model's name for it; the C file (resolved path)
    int index = 0;           // in the graph's externals (its C name: <model>_<name>)
    diag::SourceLoc loc;
  };
  std::vector<External> externals;
  std::map<std::string, double> constants;  // named scalar constants (for reports, OCPs)
  Precision precision = Precision::Double;  // of the generated model functions
  std::optional<IntegerControl> integer_control;  // at most one
  // outputs that read the integer control (its placeholder IntegerControl::value): not
  // emitted; an ocp block may bound them (vanishing constraints), nothing else
  std::vector<Output> gear_outputs;

  int nx() const { return static_cast<int>(states.size()); }
  int nu() const { return static_cast<int>(controls.size()); }
  int np() const { return static_cast<int>(params.size()); }
  int nz() const { return static_cast<int>(algebraics.size()); }
  std::vector<sym::Expr> x_vars() const;
  std::vector<sym::Expr> u_vars() const;
  std::vector<sym::Expr> p_vars() const;
  std::vector<sym::Expr> z_vars() const;
  const Output* find_output(const std::string& name) const;
};

}  // namespace rtigen::model
