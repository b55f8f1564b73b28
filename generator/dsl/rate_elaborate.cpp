// The input-rate statements of an ocp block (see "Input rates" in docs/dsl.md):
//   rate u weight w             penalty 1/2 w (u_k - u_{k-1})^2 on stages 0..N-1
//   bound rate u in [lo, hi]    lo <= u_k - u_{k-1} <= hi (hard)
// with u_{-1} the control applied at the previous sample. u may be a vector control
// (every element, the weight a scalar or one per element).
#include <cmath>

#include "dsl/ocp_statements.hpp"

namespace rtigen::dsl::ocp_detail {

namespace {

bool is_rate_bound(const ast::OcpStmt& st) {
  return st.keyword == "bound" && st.items.size() >= 2 && st.items[0].expr &&
         st.items[0].expr->kind == ast::Expr::Kind::Name && st.items[0].expr->name == "rate" &&
         st.items[1].expr;
}

// The controls a rate statement names, by index among the model's controls.
std::vector<int> rated_controls(const ast::Expr& e, const Scope& sc, const model::Model& m) {
  if (e.kind == ast::Expr::Kind::Name || e.kind == ast::Expr::Kind::Index) {
    for (const model::Symbol& s : m.states)
      if (s.name == e.name || s.name.rfind(e.name + "[", 0) == 0)
        throw Error(e.loc, "'" + e.name + "' is a state of model '" + m.name +
                               "': a rate is on a control");
  }
  Values v;
  try {
    v = sc.eval(e);
  } catch (Error&) {
    if (e.kind != ast::Expr::Kind::Name) throw;
    throw Error(e.loc, "unknown control '" + e.name + "' of model '" + m.name + "'");
  }
  std::vector<int> out;
  for (Expr x : v) {
    int c = -1;
    for (int i = 0; i < m.nu(); ++i)
      if (m.controls[i].var == x) c = i;
    if (c < 0)
      throw Error(e.loc, "a rate is on a control of model '" + m.name + "'" +
                             (e.kind == ast::Expr::Kind::Name ? ": '" + e.name + "' is not one"
                                                              : " (a name, not an expression)"));
    out.push_back(c);
  }
  return out;
}

ocp::Rate& rate_of(ocp::Problem& P, int c) {
  for (ocp::Rate& r : P.rates)
    if (r.control == c) return r;
  P.rates.push_back({});
  P.rates.back().control = c;
  return P.rates.back();
}

void read_rate_weight(const ast::OcpStmt& st, const Scope& sc, ocp::Problem& P) {
  Items it(st);
  const ast::Expr& ce = it.expr("a control");
  std::vector<int> cs = rated_controls(ce, sc, *P.model);
  it.expect_word("weight");
  const ast::Expr& we = it.expr("the rate's weight");
  std::vector<double> w = sc.numbers(we);
  it.finish();
  if (w.size() == 1) w.assign(cs.size(), w[0]);
  if (w.size() != cs.size())
    throw Error(we.loc, "the rate needs " + std::to_string(cs.size()) + " weights (one per control), found " +
                            std::to_string(w.size()));
  for (size_t k = 0; k < cs.size(); ++k) {
    if (!(w[k] > 0) || !std::isfinite(w[k])) throw Error(we.loc, "a rate weight must be positive and finite");
    ocp::Rate& r = rate_of(P, cs[k]);
    if (r.penalised)
      throw Error(ce.loc, "the rate of " + P.model->controls[cs[k]].name + " already has a weight (line " +
                              std::to_string(r.weight_loc.line) + ")");
    r.penalised = true;
    r.weight = w[k];
    r.weight_loc = ce.loc;
  }
}

void read_rate_bound(const ast::OcpStmt& st, const Scope& sc, ocp::Problem& P) {
  if (!st.label.empty()) throw Error(st.loc, "a rate bound takes no name");
  Items it(st);
  it.expr("rate");
  const ast::Expr& ce = it.expr("a control");
  std::vector<int> cs = rated_controls(ce, sc, *P.model);
  it.expect_word("in");
  const ast::Expr& re = it.expr("[lower, upper]");
  std::vector<double> lh = sc.numbers(re);
  if (lh.size() != 2) throw Error(re.loc, "expected [lower, upper]");
  for (double& v : lh) v = v >= 1e300 ? 1e300 : v <= -1e300 ? -1e300 : v;
  if (lh[0] > lh[1]) throw Error(re.loc, "the lower bound exceeds the upper bound");
  if (lh[0] <= -1e300 && lh[1] >= 1e300) throw Error(re.loc, "a rate bound needs a finite side");
  const SourceLoc sl = it.loc();
  if (it.word("soft") || it.word("l1") || it.word("l2") || it.word("backoff"))
    throw Error(sl, "a rate bound is hard: 'soft', 'l1', 'l2' and 'backoff' are not supported (use "
                "'rate u weight w' for a soft penalty)");
  it.finish();
  for (int c : cs) {
    ocp::Rate& r = rate_of(P, c);
    if (r.bounded)
      throw Error(ce.loc, "the rate of " + P.model->controls[c].name + " is already bounded (line " +
                              std::to_string(r.bound_loc.line) + ")");
    r.bounded = true;
    r.lo = lh[0];
    r.hi = lh[1];
    r.bound_loc = ce.loc;
  }
}

}  // namespace

bool rate_statement(const ast::OcpStmt& st, const Scope& sc, ocp::Problem& P) {
  const bool weight = st.keyword == "rate", bound = is_rate_bound(st);
  if (!weight && !bound) return false;
  if (P.kind == ocp::Kind::Mhe)
    throw Error(st.loc, "rates are for ocp blocks: an mhe block's controls are the applied "
                        "ones, measured");
  if (weight)
    read_rate_weight(st, sc, P);
  else
    read_rate_bound(st, sc, P);
  return true;
}

}  // namespace rtigen::dsl::ocp_detail
