// Integer controls by partial outer convexification (docs/dsl.md, "Integer controls by
// outer convexification"): `control gear in {1..5} convexify [dwell d]` and
// select(i, [v1, ..., vn]).
//
// The gear is elaborated as a placeholder variable: select(gear, [...]) becomes a chain
// of Select nodes on it, and `gear` itself reads its value. After the der equations,
// every right-hand side is rebuilt once per value of the set with the placeholder
// replaced by that constant (the Selects then fold to the entry), and the dynamics
// become sum_k w_gear[k] f(x, u, lo + k): the convexification of the dynamics, each f_k
// the model evaluated with gear k's data. Outputs that read the gear are kept apart
// (Model::gear_outputs) for the bounds an ocp block convexifies on them
// (ocp_convexify.cpp); the placeholder reaches no emitted function.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dsl/model_elaborator.hpp"
#include "dsl/substitute.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl {

using sym::Expr;

std::vector<Expr> substitute_value(sym::Graph& g, const std::vector<Expr>& roots, Expr v, double c) {
  std::uint32_t top = 0;
  for (Expr r : roots) top = std::max(top, r.id);
  std::vector<Expr> to(top + 1);
  std::vector<char> dep(top + 1, 0);
  for (std::uint32_t i = 0; i <= top; ++i) {
    const sym::Node n = g.node(Expr{i});  // (a copy: rebuilding grows the node list)
    to[i] = Expr{i};
    const int ar = sym::op_arity(n.op);
    if (n.op == sym::Op::Var) {
      if (Expr{i} == v) { to[i] = g.constant(c); dep[i] = 1; }
      continue;
    }
    dep[i] = (ar > 0 && dep[n.a.id]) || (ar > 1 && dep[n.b.id]) || (ar > 2 && dep[n.c.id]);
    if (!dep[i]) continue;
    const Expr a = to[n.a.id], b = ar > 1 ? to[n.b.id] : Expr{}, cc = ar > 2 ? to[n.c.id] : Expr{};
    using sym::Op;
    switch (n.op) {
      case Op::Add: to[i] = g.add(a, b); break;
      case Op::Sub: to[i] = g.sub(a, b); break;
      case Op::Mul: to[i] = g.mul(a, b); break;
      case Op::Div: to[i] = g.div(a, b); break;
      case Op::Pow: to[i] = g.pow(a, b); break;
      case Op::Atan2: to[i] = g.binary(Op::Atan2, a, b); break;
      case Op::PowInt: to[i] = g.powi(a, n.ivalue); break;
      case Op::Table: to[i] = g.table(n.ivalue, a); break;
      case Op::Select: to[i] = g.select(a, b, cc, n.ivalue == 1); break;
      case Op::ExtArg: break;  // (rebuilt with its External below)
      case Op::External: {     // the user's function at the rebuilt arguments
        std::vector<Expr> args = g.external_args(Expr{i});
        for (Expr& x : args) x = to[x.id];
        to[i] = g.external(n.ivalue, args).at(static_cast<std::size_t>(n.value));
        break;
      }
      case Op::ExternalJac:  // only derivatives make these, and they come later
        throw std::logic_error("substitute_value: an external Jacobian before differentiation");
      default: to[i] = g.unary(n.op, a); break;  // Neg, Sq, Sin ... Tanh
    }
  }
  std::vector<Expr> out;
  for (Expr r : roots) out.push_back(to[r.id]);
  return out;
}

}  // namespace rtigen::dsl

namespace rtigen::dsl::elab {

void ModelElaborator::integer_control(Kind k, const ast::Binding& b) {
  const ast::Target& t = b.target;
  if (k != Kind::Control)
    throw Error(b.set_lo ? b.set_loc : b.convexify_loc,
                std::string("an integer set {lo..hi} and 'convexify' are for controls only (") +
                    (k == Kind::State ? "a state" : "a param") + " has a range in [lo, hi])");
  if (!b.set_lo)
    throw Error(b.convexify_loc, "'convexify' needs a finite integer set: control " + t.name +
                                     " in {1..n} convexify");
  if (b.convexify_loc.line == 0)
    throw Error(b.set_loc, "an integer control is treated by outer convexification: write "
                           "control " + t.name + " in {lo..hi} convexify");
  if (t.index) throw Error(t.loc, "an integer control is a scalar (no [size])");
  if (m_.integer_control)
    throw Error(t.loc, "only one integer control per model (the first is '" +
                           m_.integer_control->name + "' at " + to_string(m_.integer_control->loc) + ")");
  const long lo = integer(*b.set_lo, Frame{}, "the integer set's lower end");
  const long hi = integer(*b.set_hi, Frame{}, "the integer set's upper end");
  if (hi < lo || hi - lo + 1 > 64 || hi - lo + 1 < 2)
    throw Error(b.set_loc, "the integer set {" + std::to_string(lo) + ".." + std::to_string(hi) +
                               "} must hold 2 to 64 values");
  long dwell = 0;
  if (b.dwell) {
    dwell = integer(*b.dwell, Frame{}, "the dwell");
    if (dwell < 0 || dwell > limits::kMaxIntervals)
      throw Error(start_loc(*b.dwell), "the dwell is a number of intervals, 0 or more");
  }
  const std::string wname = "w_" + t.name;
  check_new_name(t.name, t.loc);
  check_new_name(wname, t.loc);
  model::IntegerControl ic;
  ic.name = t.name;
  ic.lo = static_cast<int>(lo);
  ic.hi = static_cast<int>(hi);
  ic.first = static_cast<int>(m_.controls.size());
  ic.dwell = static_cast<int>(dwell);
  ic.loc = t.loc;
  gear_ = g_->variable(t.name);
  ic.value = gear_;
  Value w;
  w.vec = true;
  for (long i = 0; i < ic.count(); ++i) {
    const std::string name = elem_name(wname, i);
    Expr var = g_->variable(name);
    m_.controls.push_back({name, var, t.loc, std::nullopt});
    w.elems.push_back(var);
  }
  define(wname, t.loc, Entry::What::Control, w).first = ic.first;
  define(t.name, t.loc, Entry::What::Control, one(gear_));
  m_.integer_control = ic;
}

// select(i, [v1, ..., vn]): the i-th entry (1-based) for a constant i; for the integer
// control, the entry of its value (v1 for lo, vn for hi).
Value ModelElaborator::select_call(const ast::Expr& x, const Frame& f) {
  arity(x, 2);
  const ast::Expr& ix = *x.args[0];
  Value list = value(*x.args[1], f);
  if (!list.vec)
    throw Error(start_loc(*x.args[1]), "select() takes a list of values: select(i, [v1, ..., vn])");
  const long n = static_cast<long>(list.elems.size());
  Expr i = scalar(ix, f);
  if (gear_.id != 0 && i == gear_) {
    const model::IntegerControl& ic = *m_.integer_control;
    if (n != ic.count())
      throw Error(start_loc(*x.args[1]), "select(" + ic.name + ", ...) needs " +
                                             std::to_string(ic.count()) + " values (one per value of {" +
                                             std::to_string(ic.lo) + ".." + std::to_string(ic.hi) +
                                             "}), found " + std::to_string(n));
    Expr r = list.elems[n - 1];
    for (long k = n - 2; k >= 0; --k)  // gear > lo + k + 0.5 ? (later entries) : v_k
      r = g_->select(g_->sub(gear_, g_->constant(ic.lo + k + 0.5)), r, list.elems[k]);
    return one(r);
  }
  if (!fold(i))
    throw Error(start_loc(ix), "the index of select() must be an integer constant or the integer "
                               "control" + (gear_.id ? " '" + m_.integer_control->name + "'" : std::string()));
  const long k = integer(ix, f, "the index of select()");
  if (k < 1 || k > n)
    throw Error(start_loc(ix), "select() index " + std::to_string(k) + " is out of range (1.." +
                                   std::to_string(n) + ")");
  return one(list.elems[k - 1]);
}

// sum_k w[k] f(x, u, lo + k) for every der. Outputs that read the integer control move
// to gear_outputs: an ocp block may bound them (convexified as vanishing constraints,
// ocp_convexify.cpp), and they are not emitted.
void ModelElaborator::convexify_dynamics() {
  if (!m_.integer_control || gear_.id == 0) return;
  const model::IntegerControl& ic = *m_.integer_control;
  std::vector<model::Output> kept;
  for (model::Output& o : m_.outputs)
    (sym::dependency_pattern(*g_, o.values, {gear_}).rowind.empty() ? kept : m_.gear_outputs)
        .push_back(std::move(o));
  m_.outputs = std::move(kept);
  if (m_.independent && !sym::dependency_pattern(*g_, {m_.independent->rate}, {gear_}).rowind.empty())
    throw Error(m_.independent->loc, "the rate of the independent variable depends on the integer "
                                     "control '" + ic.name + "' (not supported: convexify its der "
                                     "equations through the states instead)");
  std::vector<Expr> sum(m_.xdot.size(), g_->zero());
  for (int k = 0; k < ic.count(); ++k) {
    const std::vector<Expr> fk = substitute_value(*g_, m_.xdot, gear_, ic.lo + k);
    const Expr w = m_.controls[ic.first + k].var;
    for (std::size_t j = 0; j < fk.size(); ++j) sum[j] = g_->add(sum[j], g_->mul(w, fk[j]));
  }
  m_.xdot = sum;
}

}  // namespace rtigen::dsl::elab
