#pragma once
// An optimal control problem (NMPC) or estimation problem (MHE) after elaboration:
// what the `ocp NAME of MODEL ... end` and `mhe NAME of MODEL ... end` blocks say, with
// every expression in the model's Graph. The DSL front end fills it; the solver emitter
// consumes it. Both the NMPC and the MHE solver are built from this one description:
// an MHE is a least-squares OCP whose initial state is free and carries an arrival cost.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace rtigen::ocp {

enum class IntegratorMethod { GL1, GL2, Radau3, RK4 };

struct IntegratorSpec {
  IntegratorMethod method = IntegratorMethod::GL1;
  int steps = 1;   // integrator steps per shooting interval
  int newton = 2;  // Newton iterations per step (implicit methods)
  diag::SourceLoc loc;
  diag::SourceLoc steps_loc, newton_loc;  // their numbers in the file, if given
};

enum class WeightKind {
  Diagonal,  // weight holds the ny diagonal entries
  Full,      // weight holds ny*ny entries, column-major, symmetric positive semidefinite
  Riccati,   // terminal only: from the discrete algebraic Riccati equation (generation time)
};

// ½ ‖residual(x, u) − yref_k‖²_W, yref_k and W settable at run time (W's initial value
// from the file). For the terminal term the residual may depend on x only.
struct LeastSquares {
  std::vector<sym::Expr> residual;
  WeightKind kind = WeightKind::Diagonal;
  std::vector<double> weight;
  std::vector<double> yref;  // initial reference (zeros when the file gives none)
  // `weight ... per stage` (stage cost only): a weight per stage, set_weight(s, k, W) for
  // one stage; otherwise one weight shared by the stages (N - 1 fewer NY x NY arrays)
  bool per_stage = false;
  // an ocp without `minimize lsq` but with other cost terms (an economic problem): the
  // residual is the controls with weight 0, so the solver keeps its one layout; the
  // Hessian is the terms' own
  bool zero_filler = false;
  diag::SourceLoc loc;
};

// Where the Riccati terminal weight is computed: the DARE of the discretised model
// linearised at (x, u) with the stage weight mapped through the residual's Jacobian.
struct RiccatiPoint {
  std::vector<double> x, u, p;  // p: parameter values for the linearisation
  diag::SourceLoc loc;
};

// lo <= expr(x, u) <= hi on every stage (±inf for a missing side). A bound on a single
// control or state is a simple bound; anything else a general (linearised) constraint.
// Soft: a non-negative slack per stage and constraint, penalised by l1*s + ½ l2*s², and
// the constraint becomes lo + backoff − s <= expr <= hi − backoff + s.
struct Constraint {
  std::string name;  // `bound NAME:`, or the bounded variable's name; "" for others
  sym::Expr expr;
  double lo = -1e300, hi = 1e300;
  bool soft = false;
  double l1 = 0.0, l2 = 0.0, backoff = 0.0;
  bool terminal = false;  // `terminal bound`: on x_N only (a function of x and p)
  // a side given by an expression of the parameters (`bound u in [-umax, umax]`): lo/hi
  // are then unused, the side is evaluated from each stage's parameters at prepare
  std::optional<sym::Expr> lo_param, hi_param;
  // `relax e` (a bound that reads an integer control, convexified as the vanishing
  // constraints w_i (c_i - hi) <= e, w_i (lo - c_i) <= e; dsl/ocp_convexify.cpp): e >= 0,
  // negative when not given (the default then)
  double relax = -1.0;
  diag::SourceLoc loc, relax_loc;
};

// Σ_k cᵀ z_k for z = a control: the MHE's L1 part of a Huber penalty, rho*(wp + wm).
// Stored as a linear expression in the controls.
struct LinearCost {
  sym::Expr expr;  // must be linear in the controls and independent of the states
  diag::SourceLoc loc;
};

// A cost term beyond least squares (`minimize [terminal] [linear] E`): Σ_k E(x_k, u_k, p_k)
// on the stages, or E(x_N, p_N) at node N. Linear: E affine in x and u (coefficients may
// depend on p), its gradient enters the condensed QP's gradient. General: any smooth E,
// its exact gradient, and its exact Hessian made positive definite (eigenvalues clipped)
// added to the Gauss-Newton blocks (emit/solver_costs.cpp).
struct CostTerm {
  sym::Expr expr;
  bool linear = false;
  bool terminal = false;
  diag::SourceLoc loc;
};

// NMPC only: the rate of a control, u_k - u_{k-1} on stages k = 0..N-1, with u_{-1} the
// control applied at the previous sample (`rate u weight w`: the penalty
// 1/2 w (u_k - u_{k-1})^2; `bound rate u in [lo, hi]`: a hard row of the condensed QP).
struct Rate {
  int control = -1;  // index among the model's controls
  double weight = 0.0;
  bool penalised = false, bounded = false;
  double lo = -1e300, hi = 1e300;
  diag::SourceLoc weight_loc, bound_loc;
};

// MHE only: a measured output with its standard deviation (weight σ⁻²).
struct Measurement {
  std::string name;
  std::vector<sym::Expr> values;
  std::vector<double> sigma;
  diag::SourceLoc loc;
};

// MHE: a Huber penalty on a control c in its smooth slack form: two non-negative
// variables wp, wm (added to the controls; the dynamics do not see them) with the
// least-squares residual (c - wp + wm) / sigma and the linear cost rho (wp + wm).
// Minimising over the split gives sigma^-2 c^2 / 2 for |c| <= rho sigma^2, linear growth
// beyond: small changes are smoothed, a jump is followed quickly.
struct Huber {
  int control = -1;  // index among the model's controls
  double rho = 0.0, sigma = 1.0;
  diag::SourceLoc loc;
};

struct ArrivalCost {
  std::vector<double> x_prior;        // initial prior (nx)
  std::vector<double> sigma_prior;    // initial prior standard deviation (nx)
  std::vector<double> sigma_process;  // state-noise standard deviation (nx), keeps it bounded
  diag::SourceLoc loc;
};

enum class Kind { Nmpc, Mhe };

struct Problem {
  Kind kind = Kind::Nmpc;
  std::string name;
  const model::Model* model = nullptr;  // owned by the Program
  diag::SourceLoc loc;
  int N = 10;             // shooting intervals
  diag::SourceLoc horizon_loc;  // N in the `horizon` statement
  double horizon = 1.0;   // length in the model's independent variable
  IntegratorSpec integrator;
  LeastSquares stage;
  std::optional<LeastSquares> terminal;
  std::optional<RiccatiPoint> riccati_at;
  std::vector<Constraint> constraints;
  std::vector<LinearCost> linear_costs;
  std::vector<CostTerm> cost_terms;
  std::vector<Rate> rates;  // one per rated control, in the order first written
  double levenberg_marquardt = 0.0;  // added to the condensed Hessian's diagonal
  // NMPC: feedback's QP starts from the previous sample's active set, shifted
  // (`warmstart previous`, the default), or prepare solves the QP at the predicted
  // state so that feedback starts from that active set (`warmstart predicted`)
  bool qp_predict = false;
  // the QP's cap on active-set changes per solve (`qp max_iterations K`); the generated
  // <P>_QP_MAX_ITERATIONS, settable at run time (set_max_qp_iterations)
  int qp_max_iterations = 10000;
  // the QP keeps its Goldfarb-Idnani basis Q1, an n x n array (`qp basis stored`, the
  // default), or forms its products by solves (`qp basis implicit`: no Q1, for a large
  // solver on a microcontroller; the generated <P>_QP_BASIS_STORED)
  bool qp_basis_stored = true;
  // `shift references params`: rti_shift also moves the stage references / the stage
  // parameters one stage ahead with the plan (the last stage, and node N, keep theirs)
  bool shift_references = false, shift_params = false;
  model::Precision precision = model::Precision::Double;  // of the generated solver
  // most threads the preparation runs (rtigen --threads-max): the solver's struct has an
  // integrator scratch for each
  int threads_max = 2;
  // MHE: the state measurements (state-only outputs) are the terminal residual and the
  // first part of each stage residual; the input measurements (model controls) follow;
  // then one Huber residual per `huber`. `model` then points to `augmented`, the model
  // with the Huber split variables appended to its controls.
  std::vector<Measurement> measurements;
  std::vector<int> measured_controls;      // control index of each input measurement
  std::vector<double> control_sigma;       // their standard deviations
  std::vector<Huber> hubers;
  std::optional<ArrivalCost> arrival;
  std::shared_ptr<model::Model> augmented;
};

}  // namespace rtigen::ocp
