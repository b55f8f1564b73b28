// Elaboration of ocp blocks into rtigen::ocp::Problem, and the statements ocp and mhe
// blocks share (see the "Optimal control problems" part of docs/dsl.md).
#include <cmath>

#include "dsl/limits.hpp"
#include "dsl/ocp_elaborate.hpp"
#include "dsl/ocp_statements.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl {
namespace ocp_detail {

namespace {

// `weight diag(...)`, `weight full(...)` (column-major), `weight riccati`.
void read_weight(Items& it, const Scope& sc, ocp::LeastSquares& ls, bool terminal) {
  const size_t ny = ls.residual.size();
  SourceLoc wl = it.loc();
  std::string kind = it.bare_name();
  if (kind == "riccati") {
    if (!terminal) throw Error(wl, "a Riccati weight is for the terminal cost only");
    ls.kind = ocp::WeightKind::Riccati;
    return;
  }
  if (!kind.empty()) throw Error(wl, "expected diag(...), full(...) or riccati");
  const ast::Expr& e = it.expr("diag(...) or full(...)");
  if (e.kind != ast::Expr::Kind::Call || (e.name != "diag" && e.name != "full"))
    throw Error(e.loc, "expected diag(...), full(...)" + std::string(terminal ? " or riccati" : ""));
  std::vector<double> v;
  for (const auto& a : e.args) {
    std::vector<double> x = sc.numbers(*a);
    v.insert(v.end(), x.begin(), x.end());
  }
  for (double x : v)
    if (!std::isfinite(x)) throw Error(e.loc, "weights must be finite");
  if (e.name == "diag") {
    if (v.size() == 1) v.assign(ny, v[0]);
    if (v.size() != ny)
      throw Error(e.loc, "diag(...) needs " + std::to_string(ny) + " entries (one per residual), found " +
                             std::to_string(v.size()));
    for (double x : v)
      if (x < 0) throw Error(e.loc, "weights must be non-negative");
    ls.kind = ocp::WeightKind::Diagonal;
  } else {
    if (v.size() != ny * ny)
      throw Error(e.loc, "full(...) needs " + std::to_string(ny * ny) + " entries, found " +
                             std::to_string(v.size()));
    for (size_t i = 0; i < ny; ++i)
      for (size_t j = 0; j < ny; ++j)
        if (v[i + ny * j] != v[j + ny * i]) throw Error(e.loc, "a full weight must be symmetric");
    ls.kind = ocp::WeightKind::Full;
  }
  ls.weight = v;
}

ocp::LeastSquares read_lsq(Items& it, const Scope& sc, bool terminal, ocp::Problem& P) {
  ocp::LeastSquares ls;
  ls.loc = it.loc();
  ls.residual = sc.eval(it.expr("the residual (an output name or a vector)"));
  ls.kind = ocp::WeightKind::Diagonal;
  ls.weight.assign(ls.residual.size(), 1.0);
  while (!it.done()) {
    if (it.word("weight")) {
      read_weight(it, sc, ls, terminal);
    } else if (it.word("ref")) {
      const ast::Expr& e = it.expr("the reference vector");
      ls.yref = sc.numbers(e);
      if (ls.yref.size() != ls.residual.size())
        throw Error(e.loc, "the reference needs " + std::to_string(ls.residual.size()) + " values");
    } else if (read_per_stage(it, ls, terminal)) {
    } else if (terminal && it.word("at")) {
      const ast::Expr& e = it.expr("[x..., u..., p...]");
      std::vector<double> v = sc.numbers(e);
      const model::Model& m = *P.model;
      size_t want = m.nx() + m.nu() + m.np();
      if (v.size() != want && v.size() != static_cast<size_t>(m.nx() + m.nu()))
        throw Error(e.loc, "the linearisation point needs nx + nu (+ np) = " + std::to_string(want) +
                               " values, found " + std::to_string(v.size()));
      ocp::RiccatiPoint pt;
      pt.loc = e.loc;
      pt.x.assign(v.begin(), v.begin() + m.nx());
      pt.u.assign(v.begin() + m.nx(), v.begin() + m.nx() + m.nu());
      pt.p.assign(v.begin() + m.nx() + m.nu(), v.end());
      if (pt.p.empty()) pt.p.assign(m.np(), 0.0);
      P.riccati_at = pt;
    } else {
      throw Error(it.loc(), "expected 'weight', 'ref'" + std::string(terminal ? " or 'at'" : " or 'per stage'"));
    }
  }
  for (Expr r : ls.residual)
    if (!P.model->graph->depends_on_variables(r))
      throw Error(ls.loc, "a residual entry is constant: it would only shift the cost");
  return ls;
}

}  // namespace

// `bound [NAME:] E in [lo, hi] [soft] [l1 a] [l2 b] [backoff c]`, and the same after
// `terminal` (then on x_N only: E may not read the controls).
void read_bound(const ast::OcpStmt& st, Items& it, const Scope& sc, ocp::Problem& P, bool terminal) {
  ocp::Constraint c;
  c.loc = it.loc();
  c.terminal = terminal;
  const ast::Expr& be = it.expr("the bounded expression");
  Values ex = sc.eval(be);
  // the name: the label, else a bounded variable's own name (vectors get [k])
  const std::string base = !st.label.empty() ? st.label
                           : be.kind == ast::Expr::Kind::Name ? be.name : std::string();
  it.expect_word("in");
  read_bound_range(it.expr("[lower, upper]"), sc, *P.model, c);
  while (!it.done()) {
    if (it.word("soft")) {
      c.soft = true;
    } else if (it.word("l1")) {
      c.l1 = sc.number(it.expr("the L1 weight"));
    } else if (it.word("l2")) {
      c.l2 = sc.number(it.expr("the L2 weight"));
    } else if (it.word("backoff")) {
      c.backoff = sc.number(it.expr("the backoff"));
    } else if (!terminal && it.word("relax")) {  // (checked where it is used: ocp_convexify.cpp)
      const ast::Expr& e = it.expr("the relaxation");
      c.relax_loc = e.loc;
      c.relax = sc.number(e);
      if (!(c.relax >= 0) || !std::isfinite(c.relax))
        throw Error(e.loc, "the relaxation of a vanishing constraint is a number >= 0");
    } else {
      throw Error(it.loc(), "expected 'soft', 'l1', 'l2', 'backoff'" +
                                std::string(terminal ? "" : " or 'relax'"));
    }
  }
  if ((c.l1 != 0 || c.l2 != 0 || c.backoff != 0) && !c.soft)
    throw Error(c.loc, "l1, l2 and backoff need 'soft'");
  if (c.soft && c.l1 <= 0 && c.l2 <= 0)
    throw Error(c.loc, "a soft constraint needs a positive l1 or l2 weight");
  if (c.l1 < 0 || c.l2 < 0 || c.backoff < 0)
    throw Error(c.loc, "l1, l2 and backoff must be non-negative");
  if (terminal)
    for (Expr e : ex) {
      const sym::Graph& g = *P.model->graph;
      if (!sym::dependency_pattern(g, {e}, P.model->u_vars()).rowind.empty())
        throw Error(c.loc, "a terminal bound is on x_N: it must not depend on the controls");
      const bool uses_z = P.model->nz() > 0 && sym::dependency_pattern(g, {e}, P.model->z_vars()).nnz() > 0;
      if (uses_z && sym::dependency_pattern(g, P.model->alg, P.model->u_vars()).nnz() > 0)
        throw Error(c.loc, "a terminal bound is on x_N: it must not use algebraic states whose "
                           "equations depend on the controls");
      if (!uses_z && sym::dependency_pattern(g, {e}, P.model->x_vars()).rowind.empty())
        throw Error(c.loc, "a terminal bound must depend on the states");
    }
  for (size_t k = 0; k < ex.size(); ++k) {
    c.expr = ex[k];
    c.name = base.empty() || ex.size() == 1 ? base : base + "[" + std::to_string(k) + "]";
    P.constraints.push_back(c);
  }
}

// Statements that ocp and mhe blocks share: horizon, integrator, bound, levenberg,
// precision, qp.
// Returns false for any other keyword.
bool common_statement(const ast::OcpStmt& st, Items& it, const Scope& sc, ocp::Problem& P,
                      bool& have_horizon) {
  if (st.keyword == "horizon") {
    const ast::Expr& ne = it.expr("the number of intervals");
    double n = sc.number(ne);
    if (n != std::floor(n) || n < 1 || n > limits::kMaxIntervals)
      throw Error(ne.loc, "the number of intervals must be an integer in 1.." +
                              std::to_string(limits::kMaxIntervals));
    it.expect_word("intervals");
    it.expect_word("over");
    const ast::Expr& le = it.expr("the horizon length");
    double L = sc.number(le);
    if (!(L > 0) || !std::isfinite(L)) throw Error(le.loc, "the horizon length must be positive");
    it.finish();
    P.N = static_cast<int>(n);
    P.horizon_loc = ne.loc;
    P.horizon = L;
    have_horizon = true;
  } else if (st.keyword == "integrator") {
    SourceLoc ml = it.loc();
    std::string meth = it.bare_name();
    if (meth == "gl1") P.integrator.method = ocp::IntegratorMethod::GL1;
    else if (meth == "gl2") P.integrator.method = ocp::IntegratorMethod::GL2;
    else if (meth == "radau3") P.integrator.method = ocp::IntegratorMethod::Radau3;
    else if (meth == "rk4") P.integrator.method = ocp::IntegratorMethod::RK4;
    else throw Error(ml, "unknown integrator; use gl1, gl2, radau3 or rk4");
    if (meth == "rk4" && P.model->nz() > 0)
      throw Error(ml, "model '" + P.model->name + "' has algebraic states (a DAE): use an implicit "
                      "integrator (gl1, gl2 or radau3), not rk4");
    P.integrator.loc = st.loc;
    while (!it.done()) {
      bool steps = it.word("steps");
      if (!steps) it.expect_word("newton");
      const ast::Expr& e = it.expr("a count");
      double v = sc.number(e);
      const int most = steps ? limits::kMaxIntegratorSteps : limits::kMaxNewtonIterations;
      if (v != std::floor(v) || v < 1 || v > most)
        throw Error(e.loc, std::string(steps ? "the integrator steps" : "the Newton iterations") +
                               " must be an integer in 1.." + std::to_string(most));
      (steps ? P.integrator.steps_loc : P.integrator.newton_loc) = e.loc;
      (steps ? P.integrator.steps : P.integrator.newton) = static_cast<int>(v);
    }
  } else if (st.keyword == "bound") {
    read_bound(st, it, sc, P, false);
  } else if (st.keyword == "precision") {
    const SourceLoc at = it.loc();
    const auto prec = model::parse_precision(it.bare_name());
    if (!prec) throw Error(at, "expected 'single' or 'double'");
    it.finish();
    P.precision = *prec;
  } else if (st.keyword == "levenberg") {
    const ast::Expr& e = it.expr("the Levenberg-Marquardt term");
    P.levenberg_marquardt = sc.number(e);
    if (P.levenberg_marquardt < 0) throw Error(e.loc, "must be non-negative");
    it.finish();
  } else if (st.keyword == "qp" && it.word_name("basis")) {
    const SourceLoc at = it.loc();
    const std::string basis = it.bare_name();
    if (basis != "stored" && basis != "implicit") throw Error(at, "expected 'stored' or 'implicit'");
    it.finish();
    P.qp_basis_stored = basis == "stored";
  } else if (st.keyword == "qp") {
    if (!it.word("max_iterations")) throw Error(it.loc(), "expected 'max_iterations' or 'basis' here");
    const ast::Expr& e = it.expr("the QP's iteration limit");
    const double v = sc.number(e);
    if (v != std::floor(v) || v < 1 || v > 1000000)
      throw Error(e.loc, "the QP's iteration limit must be an integer in 1..1000000");
    it.finish();
    P.qp_max_iterations = static_cast<int>(v);
  } else {
    return false;
  }
  return true;
}

namespace {

// `minimize [terminal] [linear] E` (after `minimize`): a cost term beyond least
// squares; its form is checked where it is laid out (emit/solver_costs.cpp).
ocp::CostTerm read_cost_term(Items& it, const Scope& sc) {
  ocp::CostTerm c;
  c.terminal = it.word("terminal");
  c.linear = it.word("linear");
  c.loc = it.loc();
  c.expr = sc.scalar(it.expr(c.linear ? "a linear cost expression"
                                      : "'lsq', 'linear', 'terminal' or a cost expression"));
  it.finish();
  return c;
}

}  // namespace

ocp::Problem elaborate_ocp(const ast::Block& b, const model::Model& m) {
  ocp::Problem P;
  P.kind = ocp::Kind::Nmpc;
  P.name = b.name;
  P.model = &m;
  P.precision = m.precision;  // the model's, unless a `precision` statement says otherwise
  P.loc = b.loc;
  Scope sc(m);
  bool have_horizon = false;
  for (const ast::OcpStmt& st : b.ocp_stmts) {
    Items it(st);
    if (rate_statement(st, sc, P)) continue;
    if (common_statement(st, it, sc, P, have_horizon)) continue;
    if (st.keyword == "minimize") {
      if (it.word("lsq")) P.stage = read_lsq(it, sc, false, P);
      else P.cost_terms.push_back(read_cost_term(it, sc));
    } else if (st.keyword == "terminal") {
      if (it.word("bound")) {
        read_bound(st, it, sc, P, true);
        continue;
      }
      if (!it.word("lsq")) throw Error(it.loc(), "expected 'lsq' or 'bound' after 'terminal'");
      P.terminal = read_lsq(it, sc, true, P);
    } else if (st.keyword == "shift") {
      read_shift(it, P);
    } else if (st.keyword == "warmstart") {
      const SourceLoc at = it.loc();
      const std::string w = it.bare_name();
      if (w != "predicted" && w != "previous") throw Error(at, "expected 'predicted' or 'previous'");
      P.qp_predict = w == "predicted";
      it.finish();
    } else {
      throw Error(st.loc, "unknown ocp statement '" + st.keyword +
                              "' (horizon, integrator, minimize, terminal, bound, rate, levenberg, warmstart, shift, precision, qp)");
    }
  }
  if (!have_horizon) throw Error(b.loc, "ocp '" + b.name + "' has no 'horizon' statement");
  if (P.stage.residual.empty() && !P.cost_terms.empty() && !m.u_vars().empty()) {
    P.stage.residual = m.u_vars();
    P.stage.weight.assign(P.stage.residual.size(), 0.0);
    P.stage.yref.assign(P.stage.residual.size(), 0.0);
    P.stage.zero_filler = true;
    P.stage.loc = b.loc;
  }
  if (P.stage.residual.empty())
    throw Error(b.loc, "ocp '" + b.name + "' has no cost: give it a 'minimize lsq' statement "
                       "or a 'minimize' term");
  return P;
}

}  // namespace ocp_detail

std::vector<ocp::Problem> elaborate_problems(const ast::File& file,
                                             const std::vector<model::Model>& models,
                                             diag::ErrorList& errors) {
  std::vector<ocp::Problem> out;
  for (const ast::Block& b : file.blocks) {
    if (b.kind == ast::Block::Kind::Model) continue;
    try {
      const model::Model* m = nullptr;
      for (const model::Model& x : models)
        if (x.name == b.of) m = &x;
      if (!m) throw Error(b.of_loc, "unknown model '" + b.of + "'");
      for (const model::Model& x : models)
        if (x.name == b.name) throw Error(b.name_loc, "'" + b.name + "' already names a model");
      for (const ocp::Problem& p : out)
        if (p.name == b.name) throw Error(b.name_loc, "a problem named '" + b.name + "' is defined twice");
      out.push_back(b.kind == ast::Block::Kind::Mhe ? ocp_detail::elaborate_mhe(b, *m)
                                                    : ocp_detail::elaborate_ocp(b, *m));
      ocp_detail::add_convexification(b, out.back());
    } catch (Error& e) {
      errors.add(std::move(e));
    }
  }
  return out;
}

}  // namespace rtigen::dsl
