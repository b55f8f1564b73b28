// Elaboration of expressions: constant folding, integer constants, names, indexing,
// operators, built-in and non-smooth functions, and the inline expansion of user
// functions (see model_elaborator.hpp).
#include "dsl/model_elaborator.hpp"

#include <cmath>
#include <cstdio>

#include "symbolic/interpreter.hpp"

namespace rtigen::dsl::elab {

// True if `e` is (now) a Const node. The graph folds constants as it builds; a
// variable-free expression it left unfolded is evaluated here so that every constant
// reaches the model as one number.
bool ModelElaborator::fold(Expr& e) {
  if (g_->is_const(e)) return true;
  if (g_->depends_on_variables(e)) return false;
  std::vector<double> vars(g_->num_variables(), 0.0);
  e = g_->constant(sym::evaluate<double>(*g_, {e}, vars)[0]);
  return true;
}

void ModelElaborator::check_finite(Expr e, const SourceLoc& loc, const std::string& what) {
  if (g_->is_const(e) && !std::isfinite(g_->value(e)))
    throw Error(loc, what + " is not a finite number (" +
                         (std::isnan(g_->value(e)) ? "NaN" : "infinite") + ")");
}

// An integer constant expression (vector sizes, loop bounds, indices).
long ModelElaborator::integer(const ast::Expr& x, const Frame& f, const char* what) {
  Expr e = scalar(x, f);
  if (!fold(e))
    throw Error(start_loc(x), std::string(what) + " must be an integer constant expression (it depends "
                                           "on a state, control or param)");
  double v = g_->value(e);
  if (!std::isfinite(v) || std::fabs(v) > 1e9)
    throw Error(start_loc(x), std::string(what) + " is out of range");
  if (v != std::floor(v)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    throw Error(start_loc(x), std::string(what) + " must be an integer, but it is " + buf);
  }
  return static_cast<long>(v);
}

Expr ModelElaborator::scalar(const ast::Expr& x, const Frame& f) {
  Value v = value(x, f);
  if (v.vec)
    throw Error(x.loc, x.kind == ast::Expr::Kind::Vector
                           ? "a vector literal is not allowed here (only as the whole right "
                             "side of const, let or output)"
                           : "a vector is used where a scalar is expected (pick an element "
                             "with [i] or add them with sum())");
  return v.elems[0];
}

// Entries that may appear in expressions, by name.
const Entry& ModelElaborator::readable(const std::string& n, const SourceLoc& loc, const Frame& f) {
  const Entry& e = lookup(n, loc, f);
  switch (e.what) {
    case Entry::What::Def:
      throw Error(loc, "'" + n + "' is a function; call it as " + n + "(...)");
    case Entry::What::Output:
      throw Error(loc, "output '" + n + "' cannot be used in an expression (define it "
                       "with let and output that)");
    case Entry::What::Table:
      throw Error(loc, "'" + n + "' is a table; call it as " + n + "(...)");
    default: return e;
  }
}

Value ModelElaborator::value(const ast::Expr& x, const Frame& f) {
  Guard guard(*this, x.loc);
  using EK = ast::Expr::Kind;
  switch (x.kind) {
    case EK::Number: return one(g_->constant(x.number));
    case EK::Name: {
      if (x.name == "pi" && !find(x.name, f)) return one(g_->constant(M_PI));
      const Entry& e = readable(x.name, x.loc, f);
      if (e.what == Entry::What::Independent) return one(clock(x.loc));
      if (e.open)
        throw Error(x.loc, "vector '" + x.name + "' is still being defined by its loop; "
                           "use its elements here, or the whole vector after the loop");
      return e.value;
    }
    case EK::Index: {
      const Entry& e = readable(x.name, x.loc, f);
      if (!e.value.vec && !e.open)
        throw Error(x.loc, "'" + x.name + "' is not a vector and cannot be indexed");
      long i = integer(*x.args[0], f, "an index");
      long n = e.open ? static_cast<long>(e.elem_locs.size()) : static_cast<long>(e.value.elems.size());
      if (e.open) {
        if (i < 0 || i >= n || e.elem_locs[i].line == 0)
          throw Error(start_loc(*x.args[0]), "element " + elem_name(x.name, i) + " is used before it is defined");
      } else if (i < 0 || i >= n) {
        throw Error(start_loc(*x.args[0]), "index " + std::to_string(i) + " is out of range for '" +
                                        x.name + "' (elements 0.." + std::to_string(n - 1) + ")");
      }
      return one(e.value.elems[i]);
    }
    case EK::Neg: return one(g_->neg(scalar(*x.args[0], f)));
    case EK::Binary: {
      if (!comparison_spelling(x.op).empty())
        throw Error(x.loc, "a comparison ('" + comparison_spelling(x.op) +
                               "') is only allowed as the condition of if(cond, a, b)");
      Expr a = scalar(*x.args[0], f), b = scalar(*x.args[1], f);
      if (x.op == '/' && g_->is_zero(b)) throw Error(x.loc, "division by zero");
      Expr r = x.op == '+' ? g_->add(a, b) : x.op == '-' ? g_->sub(a, b)
             : x.op == '*' ? g_->mul(a, b) : x.op == '/' ? g_->div(a, b) : g_->pow(a, b);
      check_finite(r, x.loc, "the result");
      return one(r);
    }
    case EK::Vector: {
      Value v;
      v.vec = true;
      for (const auto& a : x.args) v.elems.push_back(scalar(*a, f));
      return v;
    }
    case EK::Call: return call(x, f);
  }
  return {};
}

void ModelElaborator::arity(const ast::Expr& x, int n) {
  if (static_cast<int>(x.args.size()) != n)
    throw Error(x.loc, x.name + "() takes " + std::to_string(n) + " argument" +
                           (n == 1 ? "" : "s") + ", but " + std::to_string(x.args.size()) +
                           (x.args.size() == 1 ? " was" : " were") + " given");
}

Value ModelElaborator::call(const ast::Expr& x, const Frame& f) {
  if (!find(x.name, f)) {
    if (x.name == "select") return select_call(x, f);
    if (const Builtin* b = find_builtin(x.name)) return builtin(*b, x, f);
    if (const NonSmooth* n = find_nonsmooth(x.name)) return nonsmooth(*n, x, f);
  }
  Entry* e = find(x.name, f);
  if (!e) {
    auto it = later_.find(x.name);
    if (it != later_.end())
      throw Error(x.loc, "'" + x.name + "' is used before it is defined (at " +
                             to_string(it->second.first) + ")");
    throw Error(x.loc, "unknown function '" + x.name + "'" + suggestion(x.name, f, true));
  }
  if (e->what == Entry::What::Table) {
    arity(x, 1);
    Expr r = g_->table(e->first, scalar(*x.args[0], f));
    check_finite(r, x.loc, "the result");
    return one(r);
  }
  if (e->what == Entry::What::External) return external_call(*e, x, f);
  if (e->what != Entry::What::Def)
    throw Error(x.loc, "'" + x.name + "' is " + what_name(e->what) + ", not a function");
  return expand(*e, x, f);
}

Value ModelElaborator::builtin(const Builtin& b, const ast::Expr& x, const Frame& f) {
  arity(x, b.arity);
  if (b.kind == Builtin::Kind::Sum) {
    Value v = value(*x.args[0], f);
    if (!v.vec) throw Error(x.args[0]->loc, "sum() needs a vector");
    Expr s = v.elems[0];
    for (std::size_t i = 1; i < v.elems.size(); ++i) s = g_->add(s, v.elems[i]);
    return one(s);
  }
  if (b.kind == Builtin::Kind::If) {
    const ast::Expr& c = *x.args[0];
    if (c.kind != ast::Expr::Kind::Binary || comparison_spelling(c.op).empty())
      throw Error(start_loc(c), "the condition of if() is a comparison: l < r, l > r, l <= r or l >= r");
    Expr l = scalar(*c.args[0], f), r = scalar(*c.args[1], f);
    Expr v = apply_if(*g_, c.op, l, r, scalar(*x.args[1], f), scalar(*x.args[2], f));
    check_finite(v, x.loc, "the result");
    return one(v);
  }
  std::vector<Expr> a;
  for (const auto& arg : x.args) a.push_back(scalar(*arg, f));
  Expr r = apply_builtin(*g_, b, a);
  check_finite(r, x.loc, "the result");
  return one(r);
}

Value ModelElaborator::nonsmooth(const NonSmooth& n, const ast::Expr& x, const Frame& f) {
  arity(x, n.arity);
  double vals[2] = {0, 0};
  for (std::size_t i = 0; i < x.args.size(); ++i) {
    Expr a = scalar(*x.args[i], f);
    if (!fold(a))
      throw Error(x.loc, std::string(n.name) + " is not differentiable; " + n.advice);
    vals[i] = g_->value(a);
  }
  Expr r = g_->constant(n.fold(vals));
  check_finite(r, x.loc, "the result");
  return one(r);
}

// Inline expansion of a user function. Calls with the same scalar arguments give
// the same expression, so they are expanded once (repeated calls inside loops and
// nested functions would otherwise cost time exponential in the nesting).
Value ModelElaborator::expand(const Entry& d, const ast::Expr& x, const Frame& f) {
  const Stmt& s = *d.def;
  if (x.args.size() != s.params.size())
    throw Error(x.loc, x.name + "() takes " + std::to_string(s.params.size()) + " argument" +
                           (s.params.size() == 1 ? "" : "s") + ", but " +
                           std::to_string(x.args.size()) +
                           (x.args.size() == 1 ? " was" : " were") + " given");
  std::vector<Value> args;
  std::vector<std::uint32_t> key;
  bool memo = true;
  for (const auto& a : x.args) {
    args.push_back(value(*a, f));
    memo = memo && !args.back().vec;
    key.push_back(args.back().elems[0].id);
  }
  auto mk = std::make_pair(&s, key);
  if (memo) {
    auto it = memo_.find(mk);
    if (it != memo_.end()) return it->second;
  }
  Scope params;
  for (std::size_t i = 0; i < args.size(); ++i) {
    Entry& p = params[s.params[i].name];
    p.what = Entry::What::Let;
    p.value = std::move(args[i]);
    p.loc = s.params[i].loc;
  }
  Value r = value(*s.bindings[0].value, Frame{&params});
  if (memo) memo_[mk] = r;
  return r;
}

// Checks a def body where it is defined: names resolve to what exists at that point
// (and nothing later can change them, since names are never redefined).
void ModelElaborator::check_body(const ast::Expr& x, const Scope& params) {
  Guard guard(*this, x.loc);
  Frame f{&params};
  using EK = ast::Expr::Kind;
  if (x.kind == EK::Name || x.kind == EK::Index) {
    if (!(x.name == "pi" && x.kind == EK::Name) && !find(x.name, f)) lookup(x.name, x.loc, f);
  } else if (x.kind == EK::Call && !find(x.name, f)) {
    if (x.name == "select") arity(x, 2);
    else if (const Builtin* b = find_builtin(x.name)) arity(x, b->arity);
    else if (const NonSmooth* n = find_nonsmooth(x.name)) arity(x, n->arity);
    else if (later_.count(x.name)) lookup(x.name, x.loc, f);  // used before it is defined
    else throw Error(x.loc, "unknown function '" + x.name + "'" + suggestion(x.name, f, true));
  } else if (x.kind == EK::Call) {
    const Entry* e = find(x.name, f);
    if (e->what == Entry::What::Table) arity(x, 1);
    else if (e->what != Entry::What::Def)
      throw Error(x.loc, "'" + x.name + "' is " + what_name(e->what) + ", not a function");
    else if (x.args.size() != e->def->params.size()) arity(x, static_cast<int>(e->def->params.size()));
  }
  for (const auto& a : x.args) check_body(*a, params);
}

}  // namespace rtigen::dsl::elab
