// Elaboration of the statements that declare names: the statement dispatch, const,
// state/control/param, def and independent (see model_elaborator.hpp).
#include "dsl/model_elaborator.hpp"

#include <cmath>
#include <cstdio>

namespace rtigen::dsl::elab {

namespace {
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

void ModelElaborator::not_in_loop(const Stmt& s, int loop_depth, const char* what) {
  if (loop_depth > 0)
    throw Error(s.loc, std::string(what) + " is not allowed inside a for loop");
}

void ModelElaborator::stmt(const Stmt& s, int loop_depth) {
  switch (s.kind) {
    case Kind::Const: for (const auto& b : s.bindings) const_def(b, loop_depth); break;
    case Kind::State:
    case Kind::Control:
    case Kind::Param:
    case Kind::Algebraic:
      not_in_loop(s, loop_depth, s.kind == Kind::State ? "a state declaration"
                                 : s.kind == Kind::Control ? "a control declaration"
                                 : s.kind == Kind::Param ? "a param declaration"
                                                         : "an algebraic declaration");
      for (const auto& b : s.bindings) {
        if (b.set_lo || b.convexify_loc.line != 0) integer_control(s.kind, b);
        else declare(s.kind, b.target, b.value.get());
      }
      break;
    case Kind::Let: for (const auto& b : s.bindings) let_def(b, loop_depth, Entry::What::Let); break;
    case Kind::Output: let_def(s.bindings[0], loop_depth, Entry::What::Output); break;
    case Kind::Der: der(s.bindings[0]); break;
    case Kind::Residual: residual(s.bindings[0]); break;
    case Kind::Independent: not_in_loop(s, loop_depth, "'independent'"); independent(s); break;
    case Kind::Table: not_in_loop(s, loop_depth, "a table"); table(s); break;
    case Kind::External: not_in_loop(s, loop_depth, "an external declaration"); external(s); break;
    case Kind::Precision: {
      not_in_loop(s, loop_depth, "'precision'");
      const ast::Target& t = s.bindings[0].target;
      const auto p = model::parse_precision(t.name);
      if (!p) throw Error(t.loc, "expected 'single' or 'double'");
      m_.precision = *p;
      break;
    }
    case Kind::Def: {
      not_in_loop(s, loop_depth, "a def");
      const ast::Target& n = s.bindings[0].target;
      Scope params;
      for (const ast::Target& p : s.params) {
        if (params.count(p.name))
          throw Error(p.loc, "parameter '" + p.name + "' appears twice in " + n.name + "()");
        params[p.name].loc = p.loc;
      }
      check_new_name(n.name, n.loc);
      check_body(*s.bindings[0].value, params);
      define(n.name, n.loc, Entry::What::Def, {}).def = &s;
      break;
    }
    case Kind::For: loop(s, loop_depth); break;
  }
}

void ModelElaborator::const_def(const ast::Binding& b, int loop_depth) {
  const ast::Target& t = b.target;
  if (t.index)
    throw Error(t.loc, "a const vector is written whole: const " + t.name + " = [a, b, ...]");
  Value v = value(*b.value, Frame{});
  for (Expr& e : v.elems) {
    if (!fold(e))
      throw Error(start_loc(*b.value), "the value of const '" + t.name + "' is not constant (it "
                                "depends on a state, control, param or let)");
    check_finite(e, b.value->loc, "the value of const '" + t.name + "'");
  }
  auto ov = overrides_.find(t.name);
  if (loop_depth == 0 && ov != overrides_.end()) {
    if (v.vec) throw Error(t.loc, "const '" + t.name + "' is a vector and cannot be overridden");
    if (!std::isfinite(ov->second))
      throw Error(t.loc, "the override of const '" + t.name + "' is not a finite number");
    v.elems[0] = g_->constant(ov->second);
    used_overrides_.insert(t.name);
  }
  define(t.name, t.loc, Entry::What::Const, v);
  if (loop_depth == 0) {
    if (!v.vec) m_.constants[t.name] = g_->value(v.elems[0]);
    else
      for (std::size_t i = 0; i < v.elems.size(); ++i)
        m_.constants[elem_name(t.name, static_cast<long>(i))] = g_->value(v.elems[i]);
  }
}

// `in [lo, hi]` of a state or parameter: two finite constants, lo <= hi.
model::Range ModelElaborator::declared_range(Kind k, const ast::Target& t, const ast::Expr& r) {
  if (k == Kind::Algebraic)
    throw Error(start_loc(r), "an algebraic state has no declared range: it follows from its "
                              "equations");
  if (k == Kind::Control)
    throw Error(start_loc(r), "a control has no declared range: its limits are a bound of the ocp "
                              "block (bound " + t.name + " in [lo, hi])");
  const std::string what = "the range of '" + t.name + "'";
  if (r.kind != ast::Expr::Kind::Vector || r.args.size() != 2)
    throw Error(start_loc(r), what + " is written [lo, hi]: two numbers");
  double v[2];
  for (int i = 0; i < 2; ++i) {
    const ast::Expr& a = *r.args[i];
    Value x = value(a, Frame{});
    if (x.vec || x.elems.size() != 1)
      throw Error(start_loc(a), what + " is written [lo, hi]: two numbers, not vectors");
    if (!fold(x.elems[0]))
      throw Error(start_loc(a), what + " is not constant (it depends on a state, control, param "
                                "or let)");
    check_finite(x.elems[0], a.loc, what);
    v[i] = g_->value(x.elems[0]);
  }
  if (v[0] > v[1])
    throw Error(start_loc(r), what + " is empty: its lower end " + number_text(v[0]) +
                                  " is above its upper end " + number_text(v[1]));
  return model::Range{v[0], v[1], r.loc};
}

void ModelElaborator::declare(Kind k, const ast::Target& t, const ast::Expr* range) {
  check_new_name(t.name, t.loc);
  std::optional<model::Range> rg;
  if (range) rg = declared_range(k, t, *range);
  long n = 1;
  if (t.index) {
    n = integer(*t.index, Frame{}, "a vector size");
    if (n < 1 || n > limits::kMaxVectorSize)
      throw Error(start_loc(*t.index), "vector size " + std::to_string(n) + " of '" + t.name +
                                    "' is out of range (1 .. 1000000)");
  }
  std::vector<model::Symbol>& list = k == Kind::State ? m_.states : k == Kind::Control ? m_.controls
                                     : k == Kind::Param ? m_.params : m_.algebraics;
  Value v;
  v.vec = t.index != nullptr;
  int first = static_cast<int>(list.size());
  for (long i = 0; i < n; ++i) {
    std::string name = t.index ? elem_name(t.name, i) : t.name;
    Expr var = g_->variable(name);
    list.push_back({name, var, t.loc, rg});
    v.elems.push_back(var);
    if (k == Kind::State) der_loc_.emplace_back();
  }
  Entry& e = define(t.name, t.loc, k == Kind::State ? Entry::What::State
                                   : k == Kind::Control ? Entry::What::Control
                                   : k == Kind::Param ? Entry::What::Param : Entry::What::Algebraic, v);
  e.first = first;
}

void ModelElaborator::independent(const Stmt& s) {
  const ast::Target& t = s.bindings[0].target;
  if (m_.independent)
    throw Error(s.loc, "the independent variable is already declared (at " +
                           to_string(m_.independent->loc) + ")");
  // `independent s` alone names the variable (time, unless a later `independent s rate
  // E` gives its rate: E may then use lets that use s).
  const bool rate_later = clock_name_ == t.name && s.bindings[0].value;
  if (!clock_name_.empty() && !rate_later)
    throw Error(s.loc, "the independent variable is already declared (at " + to_string(clock_loc_) + ")");
  if (!rate_later) {
    check_new_name(t.name, t.loc);
    // Defined before the rate is read: the rate may depend on the variable itself (a
    // track's curvature kappa(s) in the speed along it).
    define(t.name, t.loc, Entry::What::Independent, {});
    clock_name_ = t.name;
    clock_loc_ = t.loc;
  }
  Entry& e = scopes_.front()[t.name];
  if (!s.bindings[0].value) return;  // `independent t`: time, by that name
  const ast::Expr& rx = *s.bindings[0].value;
  Expr rate = scalar(rx, Frame{});
  if (g_->is_zero(rate))
    throw Error(start_loc(rx), "the rate of '" + t.name + "' is identically zero");
  check_finite(rate, rx.loc, "the rate");
  e.value = one(rate);
  m_.independent = model::Independent{t.name, rate, s.loc};
}

}  // namespace rtigen::dsl::elab
