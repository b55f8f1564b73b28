// The constraints of an integer control by outer convexification (docs/dsl.md, "Integer
// controls by outer convexification"): its multipliers are simple bounds in [0, 1] and
// their sum a general QP row with lo = hi = 1, on every stage; a bound on an expression
// that reads the integer control (an engine speed through select(gear, ...)) becomes
// vanishing constraints, one row per value of the set and finite side:
//   w_k (c_k(x, u) - hi + b) <= e,   w_k (lo + b - c_k(x, u)) <= e,
// c_k the expression with gear k's data (the per-value rebuild of the dynamics), b the
// backoff, e the relaxation (`relax e`, default kDefaultRelax). Without e the rows
// vanish with w_k: at w_k = 0 and c_k beyond its bound the row and w_k >= 0 are both
// active and linearly dependent (no constraint qualification holds); with e > 0 the row
// is inactive there, and where it binds its gradient in w_k is c_k - hi != 0.
#include "dsl/ocp_statements.hpp"
#include "dsl/substitute.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl::ocp_detail {

namespace {

constexpr double kDefaultRelax = 1e-4;

bool reads(const sym::Graph& g, const std::vector<Expr>& e, Expr v) {
  return !e.empty() && !sym::dependency_pattern(g, e, {v}).rowind.empty();
}

// The rows of bound c, which reads the integer control, in place of c.
void vanishing_rows(const ocp::Constraint& c, const model::Model& m, std::vector<ocp::Constraint>& out) {
  const model::IntegerControl& ic = *m.integer_control;
  sym::Graph& g = *m.graph;
  if (c.terminal)
    throw Error(c.loc, "this terminal bound reads the integer control '" + ic.name +
                           "', which has no multipliers at x_N: bound it on the stages (bound ... in [...])");
  const double e = c.relax >= 0 ? c.relax : kDefaultRelax;
  struct Side {
    const char* tag;
    bool upper;
    Expr limit;
  };
  std::vector<Side> sides;
  if (c.lo_param || c.lo > -1e300) sides.push_back({"lo", false, c.lo_param ? *c.lo_param : g.constant(c.lo)});
  if (c.hi_param || c.hi < 1e300) sides.push_back({"hi", true, c.hi_param ? *c.hi_param : g.constant(c.hi)});
  const Expr b = g.constant(c.backoff);
  for (int k = 0; k < ic.count(); ++k) {
    const Expr ck = substitute_value(g, {c.expr}, ic.value, ic.lo + k)[0];
    const Expr w = m.controls[ic.first + k].var;
    for (const Side& s : sides) {
      const Expr excess = s.upper ? g.add(g.sub(ck, s.limit), b) : g.sub(g.add(s.limit, b), ck);
      ocp::Constraint r = c;
      r.expr = g.mul(w, excess);
      if (!g.depends_on_variables(r.expr)) continue;  // 0 <= e: c_k sits on a constant bound
      r.lo = -1e300;
      r.hi = e;
      r.lo_param.reset();
      r.hi_param.reset();
      r.backoff = 0.0;  // (inside the product: in the units of c)
      r.name = (c.name.empty() ? "" : c.name + "_") + s.tag + "_" + ic.name + std::to_string(ic.lo + k);
      out.push_back(r);
    }
  }
}

// Costs are not convexified: sum_k w_k r_k is not the convexified least squares.
void refuse_costs(const ocp::Problem& P, const model::IntegerControl& ic) {
  const sym::Graph& g = *P.model->graph;
  const std::string why = "reads the integer control '" + ic.name + "': costs are not convexified "
                          "(sum_k w_k r_k is not the cost of the switched problem); write it on the "
                          "states, the controls or the multipliers w_" + ic.name;
  if (reads(g, P.stage.residual, ic.value)) throw Error(P.stage.loc, "the least-squares residual " + why);
  if (P.terminal && reads(g, P.terminal->residual, ic.value))
    throw Error(P.terminal->loc, "the terminal residual " + why);
  for (const ocp::CostTerm& t : P.cost_terms)
    if (reads(g, {t.expr}, ic.value)) throw Error(t.loc, "this cost term " + why);
}

}  // namespace

void add_convexification(const ast::Block& b, ocp::Problem& P) {
  const model::Model& m = *P.model;
  const model::IntegerControl* icp = m.integer_control ? &*m.integer_control : nullptr;
  for (const ocp::Constraint& c : P.constraints)
    if (c.relax >= 0 && (!icp || !reads(*m.graph, {c.expr}, icp->value)))
      throw Error(c.relax_loc, "'relax' is for a bound that reads an integer control (a vanishing "
                               "constraint); this one does not");
  if (!icp) return;
  const model::IntegerControl& ic = *icp;
  if (P.kind == ocp::Kind::Mhe)
    throw Error(b.loc, "model '" + m.name + "' has the convexified integer control '" + ic.name +
                           "' (at " + to_string(ic.loc) + "): an mhe block does not estimate it");
  refuse_costs(P, ic);
  sym::Graph& g = *m.graph;
  std::vector<ocp::Constraint> rows;
  for (const ocp::Constraint& c : P.constraints) {
    if (reads(g, {c.expr}, ic.value)) {
      vanishing_rows(c, m, rows);
      continue;
    }
    for (int k = 0; k < ic.count(); ++k)
      if (c.expr == m.controls[ic.first + k].var && !c.terminal)
        throw Error(c.loc, "'" + m.controls[ic.first + k].name + "' is bounded to [0, 1] by its "
                           "convexification already");
    rows.push_back(c);
  }
  P.constraints = std::move(rows);
  Expr sum = g.zero();
  for (int k = 0; k < ic.count(); ++k) {
    const model::Symbol& w = m.controls[ic.first + k];
    ocp::Constraint c;
    c.name = w.name;
    c.expr = w.var;
    c.lo = 0.0;
    c.hi = 1.0;
    c.loc = ic.loc;
    P.constraints.push_back(c);
    sum = g.add(sum, w.var);
  }
  ocp::Constraint c;
  c.name = "w_" + ic.name + "_sum";
  c.expr = sum;
  c.lo = c.hi = 1.0;
  c.loc = ic.loc;
  P.constraints.push_back(c);
}

}  // namespace rtigen::dsl::ocp_detail
