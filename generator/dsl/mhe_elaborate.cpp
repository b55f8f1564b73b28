// Elaboration of mhe blocks (see the "Estimation problems" part of docs/dsl.md): the
// measurements, the applied controls, the Huber split and the arrival cost.
#include <cmath>

#include "dsl/ocp_statements.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl::ocp_detail {

namespace {

// [...] of n positive standard deviations (or one for all).
std::vector<double> read_deviations(Items& it, const Scope& sc, size_t n) {
  const ast::Expr& e = it.expr("the standard deviations");
  std::vector<double> s = sc.numbers(e);
  if (s.size() == 1) s.assign(n, s[0]);
  if (s.size() != n)
    throw Error(e.loc, "expected " + std::to_string(n) + " standard deviations, found " +
                           std::to_string(s.size()));
  for (double v : s)
    if (!(v > 0) || !std::isfinite(v)) throw Error(e.loc, "standard deviations must be positive");
  return s;
}

// sigma [...]
std::vector<double> read_sigma(Items& it, const Scope& sc, size_t n) {
  it.expect_word("sigma");
  return read_deviations(it, sc, n);
}

int control_index(const model::Model& m, Expr e) {
  for (int i = 0; i < m.nu(); ++i)
    if (m.controls[i].var == e) return i;
  return -1;
}

}  // namespace

ocp::Problem elaborate_mhe(const ast::Block& b, const model::Model& m) {
  if (m.nz() > 0)  // (its augmented copy of the model would need z's placeholders resized)
    throw Error(b.loc, "model '" + m.name + "' has algebraic states: an mhe block on a DAE is not "
                       "supported (an ocp block is)");
  ocp::Problem P;
  P.kind = ocp::Kind::Mhe;
  P.name = b.name;
  P.loc = b.loc;
  P.precision = m.precision;  // the model's, unless a `precision` statement says otherwise
  // The Huber split variables become controls of an augmented copy of the model (the
  // copy shares the graph; the dynamics do not depend on the new controls).
  P.augmented = std::make_shared<model::Model>(m);
  model::Model& am = *P.augmented;
  P.model = &am;
  sym::Graph& g = *am.graph;
  Scope sc0(m);
  for (const ast::OcpStmt& st : b.ocp_stmts) {
    if (st.keyword != "huber") continue;
    Items it(st);
    SourceLoc cl = it.loc();
    int c = control_index(m, sc0.scalar(it.expr("a control")));
    if (c < 0) throw Error(cl, "a Huber penalty applies to a control of the model");
    for (const ocp::Huber& h : P.hubers)
      if (h.control == c) throw Error(cl, "this control already has a Huber penalty");
    ocp::Huber h;
    h.control = c;
    h.loc = st.loc;
    it.expect_word("rho");
    const ast::Expr& re = it.expr("the Huber threshold rho");
    h.rho = sc0.number(re);
    if (!(h.rho > 0)) throw Error(re.loc, "rho must be positive");
    h.sigma = read_sigma(it, sc0, 1)[0];
    it.finish();
    P.hubers.push_back(h);
  }
  for (const ocp::Huber& h : P.hubers) {
    const std::string base = m.controls[h.control].name;
    for (const char* side : {"_wp", "_wm"})
      am.controls.push_back({base + side, g.variable(base + side), h.loc, std::nullopt});
  }
  Scope sc(am);
  bool have_horizon = false;
  std::vector<Expr> ymeas;
  std::vector<double> ysig;
  for (const ast::OcpStmt& st : b.ocp_stmts) {
    Items it(st);
    if (st.keyword == "huber") continue;
    if (rate_statement(st, sc, P)) continue;  // an error: rates are for ocp blocks
    if (common_statement(st, it, sc, P, have_horizon)) continue;
    if (st.keyword == "measure") {
      SourceLoc ml = it.loc();
      Values v = sc.eval(it.expr("the measured output or expression"));
      std::vector<double> sig = read_sigma(it, sc, v.size());
      it.finish();
      ocp::Measurement meas;
      meas.values = v;
      meas.sigma = sig;
      meas.loc = ml;
      for (size_t k = 0; k < v.size(); ++k) {
        int c = control_index(am, v[k]);
        if (c >= 0) {
          P.measured_controls.push_back(c);
          P.control_sigma.push_back(sig[k]);
        } else if (sym::dependency_pattern(g, {v[k]}, am.u_vars()).nnz() > 0) {
          throw Error(ml, "a measurement is a function of the states (and parameters) or one "
                          "control of the model (an applied control), not a mix");
        } else if (!g.depends_on_variables(v[k])) {
          throw Error(ml, "a measured entry is constant");
        } else {
          ymeas.push_back(v[k]);
          ysig.push_back(sig[k]);
        }
      }
      P.measurements.push_back(meas);
    } else if (st.keyword == "arrival") {
      ocp::ArrivalCost ac;
      ac.loc = st.loc;
      const size_t nx = m.nx();
      it.expect_word("prior");
      const ast::Expr& pe = it.expr("the prior state");
      ac.x_prior = sc.numbers(pe);
      if (ac.x_prior.size() != nx)
        throw Error(pe.loc, "the prior needs " + std::to_string(nx) + " values");
      ac.sigma_prior = read_sigma(it, sc, nx);
      it.expect_word("process");
      ac.sigma_process = read_deviations(it, sc, nx);
      it.finish();
      P.arrival = ac;
    } else if (st.keyword == "minimize") {
      throw Error(st.loc, "an mhe block's cost is its measurements' least squares, the arrival "
                          "cost and the huber penalties: 'minimize' is an ocp statement");
    } else {
      throw Error(st.loc, "unknown mhe statement '" + st.keyword +
                              "' (horizon, integrator, measure, huber, arrival, bound, levenberg, precision, qp)");
    }
  }
  if (!have_horizon) throw Error(b.loc, "mhe '" + b.name + "' has no 'horizon' statement");
  if (ymeas.empty()) throw Error(b.loc, "mhe '" + b.name + "' measures no function of the states");
  if (!P.arrival) throw Error(b.loc, "mhe '" + b.name + "' needs an 'arrival' statement");
  // Stage residual: state measurements, applied controls, Huber residuals; terminal: the
  // state measurements. Weights sigma^-2.
  P.stage.residual = ymeas;
  P.stage.kind = ocp::WeightKind::Diagonal;
  for (double s : ysig) P.stage.weight.push_back(1.0 / (s * s));
  const auto u = am.u_vars();
  for (size_t k = 0; k < P.measured_controls.size(); ++k) {
    P.stage.residual.push_back(u[P.measured_controls[k]]);
    P.stage.weight.push_back(1.0 / (P.control_sigma[k] * P.control_sigma[k]));
  }
  for (size_t k = 0; k < P.hubers.size(); ++k) {
    const ocp::Huber& h = P.hubers[k];
    Expr wp = u[m.nu() + 2 * k], wm = u[m.nu() + 2 * k + 1];
    P.stage.residual.push_back(g.add(g.sub(u[h.control], wp), wm));
    P.stage.weight.push_back(1.0 / (h.sigma * h.sigma));
    // The split alone leaves the Hessian singular along wp = wm; a weight of 1e-6 of the
    // Huber residual's on wp and wm makes it definite (the QP then needs no proximal
    // loop) and moves the penalty by a relative 1e-6.
    for (Expr w : {wp, wm}) {
      P.stage.residual.push_back(w);
      P.stage.weight.push_back(1e-6 / (h.sigma * h.sigma));
    }
    for (Expr w : {wp, wm}) {
      ocp::Constraint c;
      c.expr = w;
      c.lo = 0.0;
      c.hi = 1e300;
      c.loc = h.loc;
      P.constraints.push_back(c);
    }
    ocp::LinearCost lc;
    lc.expr = g.mul(g.constant(h.rho), g.add(wp, wm));
    lc.loc = h.loc;
    P.linear_costs.push_back(lc);
  }
  P.stage.loc = P.loc;
  ocp::LeastSquares term;
  term.residual = ymeas;
  term.kind = ocp::WeightKind::Diagonal;
  for (double s : ysig) term.weight.push_back(1.0 / (s * s));
  term.loc = P.loc;
  P.terminal = term;
  return P;
}


}  // namespace rtigen::dsl::ocp_detail
