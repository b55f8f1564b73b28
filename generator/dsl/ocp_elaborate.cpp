// Elaboration of ocp blocks into rtigen::ocp::Problem (see ocp_elaborate.hpp and the
// "Optimal control problems" part of docs/dsl.md).
#include "dsl/ocp_elaborate.hpp"

#include <cmath>

#include "dsl/builtins.hpp"
#include "dsl/error.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl {

namespace {

using sym::Expr;
using Values = std::vector<Expr>;

// Expressions of an ocp block see the model's states, controls, parameters, constants
// and outputs (whole vectors, or one element with out[i]), and `inf`.
class Scope {
 public:
  explicit Scope(const model::Model& m) : m_(m), g_(*m.graph) {}

  Values eval(const ast::Expr& e) const {
    switch (e.kind) {
      case ast::Expr::Kind::Number: return {g_.constant(e.number)};
      case ast::Expr::Kind::Name: return name(e.name, e.loc);
      case ast::Expr::Kind::Index: {
        long i = index(*e.args.at(0));
        std::string elem = e.name + "[" + std::to_string(i) + "]";
        if (const Expr* s = symbol(elem)) return {*s};
        auto c = m_.constants.find(elem);
        if (c != m_.constants.end()) return {g_.constant(c->second)};
        if (const model::Output* o = m_.find_output(e.name)) {
          if (i < 0 || i >= static_cast<long>(o->values.size()))
            throw Error(e.loc, "index " + std::to_string(i) + " is out of range for output '" +
                                   e.name + "' of size " + std::to_string(o->values.size()));
          return {o->values[i]};
        }
        throw Error(e.loc, "unknown name '" + elem + "' in model '" + m_.name + "'");
      }
      case ast::Expr::Kind::Neg: return {g_.neg(scalar(*e.args.at(0)))};
      case ast::Expr::Kind::Binary: {
        Expr a = scalar(*e.args.at(0)), b = scalar(*e.args.at(1));
        switch (e.op) {
          case '+': return {g_.add(a, b)};
          case '-': return {g_.sub(a, b)};
          case '*': return {g_.mul(a, b)};
          case '/': return {g_.div(a, b)};
          default: return {g_.pow(a, b)};
        }
      }
      case ast::Expr::Kind::Vector: {
        Values out;
        for (const auto& a : e.args) {
          Values v = eval(*a);
          out.insert(out.end(), v.begin(), v.end());
        }
        return out;
      }
      case ast::Expr::Kind::Call: return call(e);
    }
    return {};
  }

  Expr scalar(const ast::Expr& e) const {
    Values v = eval(e);
    if (v.size() != 1)
      throw Error(e.loc, "expected a scalar here, found a vector of " + std::to_string(v.size()));
    return v[0];
  }

  double number(const ast::Expr& e) const {
    Expr v = scalar(e);
    if (!g_.is_const(v)) throw Error(e.loc, "expected a constant number here");
    return g_.value(v);
  }

  std::vector<double> numbers(const ast::Expr& e) const {
    std::vector<double> out;
    for (Expr v : eval(e)) {
      if (!g_.is_const(v)) throw Error(e.loc, "expected constant numbers here");
      out.push_back(g_.value(v));
    }
    return out;
  }

 private:
  const Expr* symbol(const std::string& n) const {
    for (const auto* list : {&m_.states, &m_.controls, &m_.params})
      for (const model::Symbol& s : *list)
        if (s.name == n) return &s.var;
    return nullptr;
  }

  Values name(const std::string& n, const SourceLoc& loc) const {
    if (n == "inf") return {g_.constant(1e300)};
    if (const Expr* s = symbol(n)) return {*s};
    auto c = m_.constants.find(n);
    if (c != m_.constants.end()) return {g_.constant(c->second)};
    if (const model::Output* o = m_.find_output(n)) return o->values;
    // A vector symbol declared as om[4]: its elements in order.
    Values elems;
    for (long i = 0;; ++i) {
      const Expr* s = symbol(n + "[" + std::to_string(i) + "]");
      if (!s) break;
      elems.push_back(*s);
    }
    if (!elems.empty()) return elems;
    throw Error(loc, "unknown name '" + n + "': an ocp block sees the states, controls, "
                     "parameters, constants and outputs of model '" + m_.name + "'");
  }

  long index(const ast::Expr& e) const {
    double v = number(e);
    if (v != std::floor(v) || std::fabs(v) > 1e9) throw Error(e.loc, "an index must be an integer");
    return static_cast<long>(v);
  }

  Values call(const ast::Expr& e) const {
    const Builtin* b = find_builtin(e.name);
    if (!b) {
      if (const NonSmooth* ns = find_nonsmooth(e.name))
        throw Error(e.loc, e.name + " is not differentiable; " + ns->advice);
      throw Error(e.loc, "unknown function '" + e.name + "'");
    }
    if (b->kind == Builtin::Kind::Sum) {
      if (e.args.size() != 1) throw Error(e.loc, "sum takes one vector");
      Expr acc = g_.zero();
      for (Expr v : eval(*e.args[0])) acc = g_.add(acc, v);
      return {acc};
    }
    if (static_cast<int>(e.args.size()) != b->arity)
      throw Error(e.loc, e.name + " takes " + std::to_string(b->arity) + " argument" +
                             (b->arity == 1 ? "" : "s") + ", found " + std::to_string(e.args.size()));
    std::vector<Expr> a;
    for (const auto& x : e.args) a.push_back(scalar(*x));
    return {apply_builtin(g_, *b, a)};
  }

  const model::Model& m_;
  sym::Graph& g_;
};

// Reads the items of one statement in order.
class Items {
 public:
  Items(const ast::OcpStmt& s) : s_(s) {}
  bool done() const { return k_ >= s_.items.size(); }
  bool word(const char* w) {
    if (!done() && s_.items[k_].word == w) {
      ++k_;
      return true;
    }
    return false;
  }
  void expect_word(const char* w) {
    if (!word(w)) throw Error(loc(), std::string("expected '") + w + "' here");
  }
  const ast::Expr& expr(const char* what) {
    if (done() || !s_.items[k_].expr) throw Error(loc(), std::string("expected ") + what + " here");
    return *s_.items[k_++].expr;
  }
  // A bare name (e.g. `gl2`, `riccati`), or "" when the next item is something else.
  std::string bare_name() {
    if (done() || !s_.items[k_].expr || s_.items[k_].expr->kind != ast::Expr::Kind::Name) return "";
    return s_.items[k_++].expr->name;
  }
  SourceLoc loc() const { return done() ? s_.loc : s_.items[k_].loc; }
  void finish() {
    if (!done()) throw Error(loc(), "unexpected text at the end of '" + s_.keyword + "'");
  }

 private:
  const ast::OcpStmt& s_;
  size_t k_ = 0;
};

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
      throw Error(it.loc(), "expected 'weight', 'ref'" + std::string(terminal ? " or 'at'" : ""));
    }
  }
  for (Expr r : ls.residual)
    if (!P.model->graph->depends_on_variables(r))
      throw Error(ls.loc, "a residual entry is constant: it would only shift the cost");
  return ls;
}

// Statements that ocp and mhe blocks share: horizon, integrator, bound, levenberg.
// Returns false for any other keyword.
bool common_statement(const ast::OcpStmt& st, Items& it, const Scope& sc, ocp::Problem& P,
                      bool& have_horizon) {
  if (st.keyword == "horizon") {
    const ast::Expr& ne = it.expr("the number of intervals");
    double n = sc.number(ne);
    if (n != std::floor(n) || n < 1 || n > 10000)
      throw Error(ne.loc, "the number of intervals must be an integer in 1..10000");
    it.expect_word("intervals");
    it.expect_word("over");
    const ast::Expr& le = it.expr("the horizon length");
    double L = sc.number(le);
    if (!(L > 0) || !std::isfinite(L)) throw Error(le.loc, "the horizon length must be positive");
    it.finish();
    P.N = static_cast<int>(n);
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
    P.integrator.loc = st.loc;
    while (!it.done()) {
      bool steps = it.word("steps");
      if (!steps) it.expect_word("newton");
      const ast::Expr& e = it.expr("a count");
      double v = sc.number(e);
      if (v != std::floor(v) || v < 1 || v > 1000) throw Error(e.loc, "expected an integer in 1..1000");
      (steps ? P.integrator.steps : P.integrator.newton) = static_cast<int>(v);
    }
  } else if (st.keyword == "bound") {
    ocp::Constraint c;
    c.loc = it.loc();
    Values ex = sc.eval(it.expr("the bounded expression"));
    it.expect_word("in");
    const ast::Expr& re = it.expr("[lower, upper]");
    std::vector<double> lh = sc.numbers(re);
    if (lh.size() != 2) throw Error(re.loc, "expected [lower, upper]");
    for (double& v : lh) v = v >= 1e300 ? 1e300 : v <= -1e300 ? -1e300 : v;
    if (lh[0] > lh[1]) throw Error(re.loc, "the lower bound exceeds the upper bound");
    c.lo = lh[0];
    c.hi = lh[1];
    while (!it.done()) {
      if (it.word("soft")) {
        c.soft = true;
      } else if (it.word("l1")) {
        c.l1 = sc.number(it.expr("the L1 weight"));
      } else if (it.word("l2")) {
        c.l2 = sc.number(it.expr("the L2 weight"));
      } else if (it.word("backoff")) {
        c.backoff = sc.number(it.expr("the backoff"));
      } else {
        throw Error(it.loc(), "expected 'soft', 'l1', 'l2' or 'backoff'");
      }
    }
    if ((c.l1 != 0 || c.l2 != 0 || c.backoff != 0) && !c.soft)
      throw Error(c.loc, "l1, l2 and backoff need 'soft'");
    if (c.soft && c.l1 <= 0 && c.l2 <= 0)
      throw Error(c.loc, "a soft constraint needs a positive l1 or l2 weight");
    if (c.l1 < 0 || c.l2 < 0 || c.backoff < 0)
      throw Error(c.loc, "l1, l2 and backoff must be non-negative");
    for (Expr e : ex) {
      c.expr = e;
      P.constraints.push_back(c);
    }
  } else if (st.keyword == "levenberg") {
    const ast::Expr& e = it.expr("the Levenberg-Marquardt term");
    P.levenberg_marquardt = sc.number(e);
    if (P.levenberg_marquardt < 0) throw Error(e.loc, "must be non-negative");
    it.finish();
  } else {
    return false;
  }
  return true;
}

ocp::Problem elaborate_ocp(const ast::Block& b, const model::Model& m) {
  ocp::Problem P;
  P.kind = ocp::Kind::Nmpc;
  P.name = b.name;
  P.model = &m;
  P.loc = b.loc;
  Scope sc(m);
  bool have_horizon = false;
  for (const ast::OcpStmt& st : b.ocp_stmts) {
    Items it(st);
    if (common_statement(st, it, sc, P, have_horizon)) continue;
    if (st.keyword == "minimize") {
      if (it.word("linear")) {
        ocp::LinearCost lc;
        lc.loc = it.loc();
        lc.expr = sc.scalar(it.expr("a linear cost expression"));
        it.finish();
        P.linear_costs.push_back(lc);
      } else {
        it.expect_word("lsq");
        P.stage = read_lsq(it, sc, false, P);
      }
    } else if (st.keyword == "terminal") {
      it.expect_word("lsq");
      P.terminal = read_lsq(it, sc, true, P);
    } else {
      throw Error(st.loc, "unknown ocp statement '" + st.keyword +
                              "' (horizon, integrator, minimize, terminal, bound, levenberg)");
    }
  }
  if (!have_horizon) throw Error(b.loc, "ocp '" + b.name + "' has no 'horizon' statement");
  if (P.stage.residual.empty())
    throw Error(b.loc, "ocp '" + b.name + "' has no 'minimize lsq' statement");
  return P;
}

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

ocp::Problem elaborate_mhe(const ast::Block& b, const model::Model& m) {
  ocp::Problem P;
  P.kind = ocp::Kind::Mhe;
  P.name = b.name;
  P.loc = b.loc;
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
      am.controls.push_back({base + side, g.variable(base + side), h.loc});
  }
  Scope sc(am);
  bool have_horizon = false;
  std::vector<Expr> ymeas;
  std::vector<double> ysig;
  for (const ast::OcpStmt& st : b.ocp_stmts) {
    Items it(st);
    if (st.keyword == "huber") continue;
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
    } else {
      throw Error(st.loc, "unknown mhe statement '" + st.keyword +
                              "' (horizon, integrator, measure, huber, arrival, bound, levenberg)");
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

}  // namespace

std::vector<ocp::Problem> elaborate_problems(const ast::File& file,
                                             const std::vector<model::Model>& models) {
  std::vector<ocp::Problem> out;
  for (const ast::Block& b : file.blocks) {
    if (b.kind == ast::Block::Kind::Model) continue;
    const model::Model* m = nullptr;
    for (const model::Model& x : models)
      if (x.name == b.of) m = &x;
    if (!m) throw Error(b.of_loc, "unknown model '" + b.of + "'");
    for (const model::Model& x : models)
      if (x.name == b.name) throw Error(b.name_loc, "'" + b.name + "' already names a model");
    for (const ocp::Problem& p : out)
      if (p.name == b.name) throw Error(b.name_loc, "a problem named '" + b.name + "' is defined twice");
    out.push_back(b.kind == ast::Block::Kind::Mhe ? elaborate_mhe(b, *m) : elaborate_ocp(b, *m));
  }
  return out;
}

}  // namespace rtigen::dsl
