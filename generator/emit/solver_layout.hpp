#pragma once
// The first step of a solver unit: what the OCP block says, checked and laid out as
// the sizes and constant tables the generated C needs (solver_layout.cpp). The header,
// source, descriptor, report and kit steps (solver_emitter.cpp, solver_header.cpp,
// kit_emitter.cpp) all read this one description.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emit/solver_costs.hpp"
#include "ocp/ocp.hpp"

namespace rtigen::emit {

struct SolverLayout {
  const ocp::Problem* problem = nullptr;
  const model::Model* model = nullptr;
  std::string p, PU;  // prefix, upper-case prefix
  bool mhe = false;
  int nx = 0, nu = 0, np = 0, ny = 0, nyn = 0;
  int nh = 0, nhn = 0;  // path rows per stage, terminal rows
  int ns = 0, nv = 0;   // slacks per stage, QP variables per stage (nu + ns)
  int nrow = 0;         // QP rows per stage (a soft row counts twice)
  int nsn = 0, nrown = 0;  // slacks at node N (its soft terminal rows), QP rows at node N
  bool ls_const = false;  // the stage Jacobians are constants (LINEAR_LS)
  std::vector<double> lbu, ubu;                   // per model control
  std::vector<const ocp::Constraint*> path;      // stage rows
  std::vector<const ocp::Constraint*> terminal;  // state-only: also at N (soft: a slack)
  std::vector<int> slack, uses_u;                 // per path row (size max(nh, 1))
  std::vector<double> l1, l2, backoff, lbh, ubh, lbhN, ubhN;
  std::vector<int> slackN;                        // per terminal row: its slack or -1
  std::vector<double> l1N, l2N, backoffN;
  std::vector<double> lin;                        // linear cost per stage variable
  CostLayout cost, costN;  // the other cost terms on the stages, at node N (solver_costs.hpp)
  // input rates (ocp::Rate): the penalty's weight per model control (0: none), and the
  // rate rows of each stage, after its path rows (nrate of the nrow): control, bounds
  bool rates = false;
  int nrate = 0;
  std::vector<double> rate_w, rate_lo, rate_hi;
  std::vector<int> rate_u;
  std::vector<double> W, WN, yref, yrefN;
  // the bound sides given by parameters (solver_perstage.hpp): each side's array (0 lbu,
  // 1 ubu, 2 lbh, 3 ubh, 4 lbhN, 5 ubhN), its entry there, its expression of p
  std::vector<int> pb_target, pb_index;
  std::vector<sym::Expr> pb_expr;
  nlohmann::json riccati;                         // the DARE's figures, if it was solved
  std::string source_dir;  // the model file's folder: model lines are named relative to it
};

// Throws dsl::Error (with the offending statement's location) for a problem that the
// solver cannot take.
SolverLayout lay_out_solver(const ocp::Problem& P);

// True when some of f depends on some of vars (Var nodes).
bool depends_on_any(const sym::Graph& g, const std::vector<sym::Expr>& f,
                    const std::vector<sym::Expr>& vars);

// The C name of path row i (or terminal row i): the model's `bound NAME:` or, for an
// unnamed bound of a single variable, that variable ("ey"); else "row<i>".
std::string row_name(const SolverLayout& L, bool terminal, int i);

}  // namespace rtigen::emit
