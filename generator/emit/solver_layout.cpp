// lay_out_solver: the checks and tables of a solver unit (see solver_layout.hpp).
#include "emit/solver_layout.hpp"

#include <algorithm>
#include <cctype>

#include "dsl/diagnostics.hpp"
#include "emit/algebraic.hpp"
#include "emit/kernel_text.hpp"
#include "emit/solver_perstage.hpp"
#include "ocp/riccati.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

bool depends_on_any(const sym::Graph& g, const std::vector<sym::Expr>& f,
                    const std::vector<sym::Expr>& vars) {
  if (vars.empty() || f.empty()) return false;
  return sym::dependency_pattern(g, f, vars).nnz() > 0;
}

namespace {

using sym::Expr;

// True when the residual is affine in x and u, its Jacobians constants (acados'
// LINEAR_LS): then Q, S, R = J' W J change only with W, and prepare reuses them.
bool stage_jacobians_constant(sym::Graph& g, const std::vector<Expr>& r, const std::vector<Expr>& x,
                              const std::vector<Expr>& u) {
  for (const std::vector<Expr>* vars : {&x, &u}) {
    if (vars->empty()) continue;
    for (Expr e : sym::jacobian(g, r, *vars).dense_column_major(g))
      if (!g.is_const(e)) return false;
  }
  return true;
}

// Which variable index a Var node is, among a list of Var nodes (-1: none).
int index_in(const std::vector<Expr>& vars, Expr e) {
  for (size_t k = 0; k < vars.size(); ++k)
    if (vars[k] == e) return static_cast<int>(k);
  return -1;
}

std::vector<double> full_weight(const ocp::LeastSquares& ls) {
  const size_t n = ls.residual.size();
  std::vector<double> W(n * n, 0.0);
  if (ls.kind == ocp::WeightKind::Diagonal)
    for (size_t i = 0; i < n; ++i) W[i + n * i] = ls.weight.at(i);
  else
    W = ls.weight;
  return W;
}

// Control bounds into lbu/ubu; every other constraint a path row, the state-only ones
// also a terminal row, and a `terminal bound` a terminal row only.
void classify(const ocp::Problem& P, SolverLayout& L) {
  const model::Model& m = *P.model;
  const sym::Graph& g = *m.graph;
  const auto u = m.u_vars();
  L.lbu.assign(m.nu(), -1e300);
  L.ubu.assign(m.nu(), 1e300);
  for (const ocp::Constraint& k : P.constraints) {
    int iu = index_in(u, k.expr);
    if (iu >= 0 && !k.soft) {
      if (!k.lo_param) L.lbu[iu] = std::max(L.lbu[iu], k.lo);  // else: at prepare
      if (!k.hi_param) L.ubu[iu] = std::min(L.ubu[iu], k.hi);
      if (L.lbu[iu] > L.ubu[iu])
        throw dsl::Error(k.loc, "the bounds of control " + m.controls[iu].name + " admit no value");
      continue;
    }
    if (!g.depends_on_variables(k.expr))
      throw dsl::Error(k.loc, "this constraint does not depend on any state or control");
    if (!k.terminal) L.path.push_back(&k);
    if (!depends_on_controls(m, {k.expr})) L.terminal.push_back(&k);  // soft: a slack at N
  }
}

// Slacks, penalties, bounds and which rows read the controls, per path row.
void lay_out_rows(sym::Graph& g, const std::vector<Expr>& u, SolverLayout& L) {
  L.nh = static_cast<int>(L.path.size());
  L.nhn = static_cast<int>(L.terminal.size());
  const size_t n = std::max(L.nh, 1);
  L.slack.assign(n, -1);
  L.uses_u.assign(n, 0);
  L.l1.assign(n, 0.0);
  L.l2.assign(n, 0.0);
  L.backoff.assign(n, 0.0);
  for (int i = 0; i < L.nh; ++i) {
    const ocp::Constraint& k = *L.path[i];
    if (k.soft) {
      L.slack[i] = L.ns++;
      L.l1[i] = k.l1;
      L.l2[i] = k.l2;
      L.backoff[i] = k.backoff;
    }
    L.nrow += k.soft ? 2 : 1;
    L.uses_u[i] = depends_on_any(g, {k.expr}, u) || depends_on_controls(*L.model, {k.expr}) ? 1 : 0;
    L.lbh.push_back(k.lo_param ? -1e300 : k.lo);  // a side given by parameters: at prepare
    L.ubh.push_back(k.hi_param ? 1e300 : k.hi);
  }
  // the terminal rows: a soft one has a slack of its own at node N (the last NSN QP
  // variables) and two rows, as on the stages
  const size_t nN = std::max(L.nhn, 1);
  L.slackN.assign(nN, -1);
  L.l1N.assign(nN, 0.0);
  L.l2N.assign(nN, 0.0);
  L.backoffN.assign(nN, 0.0);
  for (int i = 0; i < L.nhn; ++i) {
    const ocp::Constraint& k = *L.terminal[i];
    if (k.soft) {
      L.slackN[i] = L.nsn++;
      L.l1N[i] = k.l1;
      L.l2N[i] = k.l2;
      L.backoffN[i] = k.backoff;
    }
    L.nrown += k.soft ? 2 : 1;
    L.lbhN.push_back(k.lo_param ? -1e300 : k.lo);
    L.ubhN.push_back(k.hi_param ? 1e300 : k.hi);
  }
  L.nv = L.nu + L.ns;
}

// Linear cost: a constant gradient over the controls.
void lay_out_linear_cost(const ocp::Problem& P, sym::Graph& g, SolverLayout& L) {
  const auto x = P.model->x_vars(), u = P.model->u_vars();
  L.lin.assign(std::max(L.nv, 1), 0.0);
  for (const ocp::LinearCost& lc : P.linear_costs) {
    if (depends_on_any(g, {lc.expr}, x))
      throw dsl::Error(lc.loc, "a linear cost term must not depend on the states");
    sym::SparseExprMatrix J = sym::jacobian(g, {lc.expr}, u);
    for (int j = 0; j < L.nu; ++j) {
      Expr d = J.at(0, j, g);
      if (g.depends_on_variables(d))
        throw dsl::Error(lc.loc, "this cost term is not linear in the controls");
      L.lin[j] += g.value(d);
    }
  }
}

// Input rates: a weight per control, and one row per stage and bounded rate after the
// stage's path rows (so that the QP's active set shifts with them, ocp_rti.c).
void lay_out_rates(const ocp::Problem& P, SolverLayout& L) {
  L.rates = !P.rates.empty();
  L.rate_w.assign(std::max(L.nu, 1), 0.0);
  for (const ocp::Rate& r : P.rates) {
    if (r.penalised) L.rate_w[r.control] = r.weight;
    if (!r.bounded) continue;
    L.rate_u.push_back(r.control);
    L.rate_lo.push_back(r.lo);
    L.rate_hi.push_back(r.hi);
  }
  L.nrate = static_cast<int>(L.rate_u.size());
  L.nrow += L.nrate;
  for (std::vector<double>* v : {&L.rate_lo, &L.rate_hi})
    if (v->empty()) v->push_back(0.0);
  if (L.rate_u.empty()) L.rate_u.push_back(0);
}

// Weights (the terminal one may come from the Riccati equation), references, and the
// slacks' bounds after the controls'.
void lay_out_cost(const ocp::Problem& P, SolverLayout& L) {
  L.W = full_weight(P.stage);
  if (P.terminal) {
    if (P.terminal->kind == ocp::WeightKind::Riccati) {
      ocp::RiccatiResult rr;
      try {
        rr = ocp::terminal_weight_from_riccati(P);
      } catch (const dsl::Error&) {
        throw;
      } catch (const std::runtime_error& e) {  // e.g. an external function, which it cannot run
        throw dsl::Error(P.terminal->loc, std::string("the Riccati weight: ") + e.what());
      }
      L.WN = rr.WN;
      L.riccati = {{"iterations", rr.iterations}, {"residual", rr.residual}};
    } else {
      L.WN = full_weight(*P.terminal);
    }
  }
  L.yref = P.stage.yref;
  L.yrefN = P.terminal ? P.terminal->yref : std::vector<double>{};
  L.yref.resize(L.ny, 0.0);
  L.yrefN.resize(L.nyn, 0.0);
  for (int i = 0; i < L.ns; ++i) {
    L.lbu.push_back(0.0);
    L.ubu.push_back(1e300);
  }
}

}  // namespace

SolverLayout lay_out_solver(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  sym::Graph& g = *m.graph;
  SolverLayout L;
  L.problem = &P;
  L.model = &m;
  L.p = P.name;
  L.PU = upper(P.name);
  L.mhe = P.kind == ocp::Kind::Mhe;
  L.nx = m.nx();
  L.nu = m.nu();
  L.np = m.np();
  if (P.N < 1) throw dsl::Error(P.loc, "the horizon needs at least one interval");
  if (L.mhe && P.N < 2) throw dsl::Error(P.loc, "an estimation window needs at least two intervals");
  if (P.stage.residual.empty()) throw dsl::Error(P.loc, "the problem has no stage residual");
  L.ny = static_cast<int>(P.stage.residual.size());
  L.nyn = P.terminal ? static_cast<int>(P.terminal->residual.size()) : 0;
  if (P.terminal && depends_on_controls(m, P.terminal->residual))
    throw dsl::Error(P.terminal->loc, "the terminal residual must not depend on the controls");
  if (!m.externals.empty() && P.precision != m.precision)
    throw dsl::Error(P.loc, "model '" + m.name + "' calls external C functions, written in its "
                            "precision: the solver must have it too (no 'precision' statement)");
  classify(P, L);
  lay_out_rows(g, m.u_vars(), L);
  lay_out_param_bounds(P, L);
  lay_out_linear_cost(P, g, L);
  lay_out_costs(P, L);
  lay_out_rates(P, L);
  lay_out_cost(P, L);
  // a general stage cost's Hessian changes the blocks Q, S, R with the point; a weight
  // per stage, or an MHE's measurement weights (mhe_gate.c), make the blocks differ
  // between stages; a residual of algebraic states changes with the point: then none is
  // reused
  L.ls_const = !L.mhe && !P.stage.per_stage && !uses_algebraic(m, P.stage.residual) &&
               stage_jacobians_constant(g, P.stage.residual, m.x_vars(), m.u_vars()) &&
               L.cost.support.empty();
  return L;
}

std::string row_name(const SolverLayout& L, bool terminal, int i) {
  const ocp::Constraint& k = *(terminal ? L.terminal : L.path).at(i);
  std::string n;
  for (char c : k.name) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  while (!n.empty() && n.back() == '_') n.pop_back();
  return n.empty() ? "row" + std::to_string(i) : n;
}

}  // namespace rtigen::emit
