// Elaboration of model blocks (see elaborate.hpp and docs/dsl.md).
#include "dsl/elaborate.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>

#include "dsl/builtins.hpp"
#include "dsl/error.hpp"
#include "dsl/limits.hpp"
#include "symbolic/interpreter.hpp"

namespace rtigen::dsl {
namespace {

using ast::Stmt;
using sym::Expr;
using Kind = Stmt::Kind;

// A value during elaboration: a scalar or a vector of scalar expressions.
struct Value {
  std::vector<Expr> elems;
  bool vec = false;
};

// What a name stands for.
struct Entry {
  enum class What { Const, State, Control, Param, Let, LoopVar, Output, Def, Independent };
  What what = What::Let;
  Value value;
  SourceLoc loc;
  // Vectors defined element by element inside a loop: the place each element was
  // defined (line 0 = not yet); `open` until the outermost loop ends.
  std::vector<SourceLoc> elem_locs;
  bool open = false;
  int first = 0;                // State: index in model.states; Output: in model.outputs
  const Stmt* def = nullptr;    // Def
};

using Scope = std::map<std::string, Entry>;

const char* what_name(Entry::What w) {
  switch (w) {
    case Entry::What::Const: return "a const";
    case Entry::What::State: return "a state";
    case Entry::What::Control: return "a control";
    case Entry::What::Param: return "a param";
    case Entry::What::Let: return "a let";
    case Entry::What::LoopVar: return "a loop variable";
    case Entry::What::Output: return "an output";
    case Entry::What::Def: return "a function";
    case Entry::What::Independent: return "the independent variable";
  }
  return "?";
}

// Where an expression starts (a binary node's own loc is its operator).
const SourceLoc& start_loc(const ast::Expr& x) {
  const ast::Expr* e = &x;
  while (e->kind == ast::Expr::Kind::Binary) e = e->args[0].get();
  return e->loc;
}

std::string elem_name(const std::string& n, long i) { return n + "[" + std::to_string(i) + "]"; }

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int prev = d[0];
    d[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      int cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

// Where the body of a user function is being expanded: its parameters, then the model
// scope (a def sees only what was defined before it, and defs are model-level).
struct Frame {
  const Scope* params = nullptr;
};

class ModelElaborator {
 public:
  ModelElaborator(const ast::Block& b, const std::map<std::string, double>& overrides,
                  std::set<std::string>& used_overrides, long& loop_iterations)
      : block_(b), overrides_(overrides), used_overrides_(used_overrides),
        iterations_(loop_iterations) {}

  model::Model run() {
    m_.name = block_.name;
    m_.loc = block_.loc;
    g_ = m_.graph.get();
    scopes_.emplace_back();
    prescan(block_.stmts, false);
    for (const Stmt& s : block_.stmts) stmt(s, 0);
    finish();
    return std::move(m_);
  }

 private:
  // ---------------------------------------------------------------- names ------------
  // Every name the block defines anywhere, so that a miss can say "used before it is
  // defined" (which is also how a would-be cycle shows up) rather than "unknown".
  void prescan(const std::vector<Stmt>& stmts, bool in_loop) {
    for (const Stmt& s : stmts) {
      if (s.kind == Kind::For) { prescan(s.body, true); continue; }
      if (s.kind == Kind::Der) continue;
      for (const ast::Binding& b : s.bindings) {
        bool local = in_loop && !b.target.index && s.kind != Kind::State &&
                     s.kind != Kind::Control && s.kind != Kind::Param;
        later_.emplace(b.target.name, std::make_pair(b.target.loc, local));
      }
    }
  }

  Entry* find(const std::string& n, const Frame& f) {
    if (f.params) {
      auto it = f.params->find(n);
      if (it != f.params->end()) return const_cast<Entry*>(&it->second);
      auto jt = scopes_.front().find(n);
      return jt == scopes_.front().end() ? nullptr : &jt->second;
    }
    for (auto s = scopes_.rbegin(); s != scopes_.rend(); ++s) {
      auto it = s->find(n);
      if (it != s->end()) return &it->second;
    }
    return nullptr;
  }

  std::string suggestion(const std::string& n, const Frame& f) const {
    // Short names are too close to everything to suggest anything useful.
    if (n.size() <= 2) return "";
    std::string best;
    int best_d = n.size() <= 4 ? 1 : 2;
    auto consider = [&](const Scope& s) {
      for (const auto& kv : s) {
        int d = edit_distance(n, kv.first);
        if (d <= best_d && (best.empty() || d < best_d)) { best = kv.first; best_d = d; }
      }
    };
    if (f.params) consider(*f.params);
    for (const Scope& s : scopes_) consider(s);
    return best.empty() ? "" : "; did you mean '" + best + "'?";
  }

  Entry& lookup(const std::string& n, const SourceLoc& loc, const Frame& f) {
    if (Entry* e = find(n, f)) return *e;
    if (find_builtin(n) || find_nonsmooth(n))
      throw Error(loc, "'" + n + "' is a function; call it as " + n + "(...)");
    auto it = later_.find(n);
    if (it != later_.end()) {
      if (it->second.second)
        throw Error(loc, "'" + n + "' is local to the for loop that defines it (at " +
                             to_string(it->second.first) + ") and is not visible here");
      throw Error(loc, "'" + n + "' is used before it is defined (at " +
                           to_string(it->second.first) + "); names must be defined before use");
    }
    throw Error(loc, "unknown name '" + n + "'" + suggestion(n, f));
  }

  void check_new_name(const std::string& n, const SourceLoc& loc) {
    if (is_builtin_name(n))
      throw Error(loc, "'" + n + "' is a built-in " + std::string(n == "pi" ? "constant" : "function") +
                           " and cannot be redefined");
    if (Entry* e = find(n, Frame{}))
      throw Error(loc, "'" + n + "' is already defined (as " + what_name(e->what) + " at " +
                           to_string(e->loc) + ")");
  }

  Entry& define(const std::string& n, const SourceLoc& loc, Entry::What w, Value v,
                bool model_scope = false) {
    check_new_name(n, loc);
    Entry& e = (model_scope ? scopes_.front() : scopes_.back())[n];
    e.what = w;
    e.value = std::move(v);
    e.loc = loc;
    return e;
  }

  // ---------------------------------------------------------- constants --------------
  // True if `e` is (now) a Const node. The graph folds constants as it builds; a
  // variable-free expression it left unfolded is evaluated here so that every constant
  // reaches the model as one number.
  bool fold(Expr& e) {
    if (g_->is_const(e)) return true;
    if (g_->depends_on_variables(e)) return false;
    std::vector<double> vars(g_->num_variables(), 0.0);
    e = g_->constant(sym::evaluate<double>(*g_, {e}, vars)[0]);
    return true;
  }

  void check_finite(Expr e, const SourceLoc& loc, const std::string& what) {
    if (g_->is_const(e) && !std::isfinite(g_->value(e)))
      throw Error(loc, what + " is not a finite number (" +
                           (std::isnan(g_->value(e)) ? "NaN" : "infinite") + ")");
  }

  // An integer constant expression (vector sizes, loop bounds, indices).
  long integer(const ast::Expr& x, const Frame& f, const char* what) {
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

  // ---------------------------------------------------------- expressions ------------
  class Guard {
   public:
    Guard(ModelElaborator& m, const SourceLoc& loc) : m_(m) {
      if (++m_.depth_ > limits::kMaxExpansionDepth)
        throw Error(loc, "expression is nested too deeply after expanding user functions");
      if (++m_.steps_ > limits::kMaxElaborationSteps)
        throw Error(loc, "model is too large: expanding loops and functions takes more than "
                         "4,000,000 operations");
    }
    ~Guard() { --m_.depth_; }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;

   private:
    ModelElaborator& m_;
  };

  Expr scalar(const ast::Expr& x, const Frame& f) {
    Value v = value(x, f);
    if (v.vec)
      throw Error(x.loc, x.kind == ast::Expr::Kind::Vector
                             ? "a vector literal is not allowed here (only as the whole right "
                               "side of const, let or output)"
                             : "a vector is used where a scalar is expected (pick an element "
                               "with [i] or add them with sum())");
    return v.elems[0];
  }

  static Value one(Expr e) { return Value{{e}, false}; }

  // Entries that may appear in expressions, by name.
  const Entry& readable(const std::string& n, const SourceLoc& loc, const Frame& f) {
    const Entry& e = lookup(n, loc, f);
    switch (e.what) {
      case Entry::What::Def:
        throw Error(loc, "'" + n + "' is a function; call it as " + n + "(...)");
      case Entry::What::Output:
        throw Error(loc, "output '" + n + "' cannot be used in an expression (define it "
                         "with let and output that)");
      case Entry::What::Independent:
        throw Error(loc, "'" + n + "' is the independent variable; the model cannot depend "
                         "on it");
      default: return e;
    }
  }

  Value value(const ast::Expr& x, const Frame& f) {
    Guard guard(*this, x.loc);
    using EK = ast::Expr::Kind;
    switch (x.kind) {
      case EK::Number: return one(g_->constant(x.number));
      case EK::Name: {
        if (x.name == "pi" && !find(x.name, f)) return one(g_->constant(M_PI));
        const Entry& e = readable(x.name, x.loc, f);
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

  void arity(const ast::Expr& x, int n) {
    if (static_cast<int>(x.args.size()) != n)
      throw Error(x.loc, x.name + "() takes " + std::to_string(n) + " argument" +
                             (n == 1 ? "" : "s") + ", but " + std::to_string(x.args.size()) +
                             (x.args.size() == 1 ? " was" : " were") + " given");
  }

  Value call(const ast::Expr& x, const Frame& f) {
    if (!find(x.name, f)) {
      if (const Builtin* b = find_builtin(x.name)) return builtin(*b, x, f);
      if (const NonSmooth* n = find_nonsmooth(x.name)) return nonsmooth(*n, x, f);
    }
    Entry* e = find(x.name, f);
    if (!e) {
      auto it = later_.find(x.name);
      if (it != later_.end())
        throw Error(x.loc, "'" + x.name + "' is used before it is defined (at " +
                               to_string(it->second.first) + ")");
      throw Error(x.loc, "unknown function '" + x.name + "'" + suggestion(x.name, f));
    }
    if (e->what != Entry::What::Def)
      throw Error(x.loc, "'" + x.name + "' is " + what_name(e->what) + ", not a function");
    return expand(*e, x, f);
  }

  Value builtin(const Builtin& b, const ast::Expr& x, const Frame& f) {
    arity(x, b.arity);
    if (b.kind == Builtin::Kind::Sum) {
      Value v = value(*x.args[0], f);
      if (!v.vec) throw Error(x.args[0]->loc, "sum() needs a vector");
      Expr s = v.elems[0];
      for (std::size_t i = 1; i < v.elems.size(); ++i) s = g_->add(s, v.elems[i]);
      return one(s);
    }
    std::vector<Expr> a;
    for (const auto& arg : x.args) a.push_back(scalar(*arg, f));
    Expr r = apply_builtin(*g_, b, a);
    check_finite(r, x.loc, "the result");
    return one(r);
  }

  Value nonsmooth(const NonSmooth& n, const ast::Expr& x, const Frame& f) {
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
  Value expand(const Entry& d, const ast::Expr& x, const Frame& f) {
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
  void check_body(const ast::Expr& x, const Scope& params) {
    Guard guard(*this, x.loc);
    Frame f{&params};
    using EK = ast::Expr::Kind;
    if (x.kind == EK::Name || x.kind == EK::Index) {
      if (!(x.name == "pi" && x.kind == EK::Name) && !find(x.name, f)) lookup(x.name, x.loc, f);
    } else if (x.kind == EK::Call && !find(x.name, f)) {
      if (const Builtin* b = find_builtin(x.name)) arity(x, b->arity);
      else if (const NonSmooth* n = find_nonsmooth(x.name)) arity(x, n->arity);
      else lookup(x.name, x.loc, f);
    } else if (x.kind == EK::Call) {
      const Entry* e = find(x.name, f);
      if (e->what != Entry::What::Def)
        throw Error(x.loc, "'" + x.name + "' is " + what_name(e->what) + ", not a function");
      if (x.args.size() != e->def->params.size()) arity(x, static_cast<int>(e->def->params.size()));
    }
    for (const auto& a : x.args) check_body(*a, params);
  }

  // ---------------------------------------------------------- statements -------------
  void not_in_loop(const Stmt& s, int loop_depth, const char* what) {
    if (loop_depth > 0)
      throw Error(s.loc, std::string(what) + " is not allowed inside a for loop");
  }

  void stmt(const Stmt& s, int loop_depth) {
    switch (s.kind) {
      case Kind::Const: for (const auto& b : s.bindings) const_def(b, loop_depth); break;
      case Kind::State:
      case Kind::Control:
      case Kind::Param:
        not_in_loop(s, loop_depth, s.kind == Kind::State ? "a state declaration"
                                   : s.kind == Kind::Control ? "a control declaration"
                                                             : "a param declaration");
        for (const auto& b : s.bindings) declare(s.kind, b.target);
        break;
      case Kind::Let: for (const auto& b : s.bindings) let_def(b, loop_depth, Entry::What::Let); break;
      case Kind::Output: let_def(s.bindings[0], loop_depth, Entry::What::Output); break;
      case Kind::Der: der(s.bindings[0]); break;
      case Kind::Independent: not_in_loop(s, loop_depth, "'independent'"); independent(s); break;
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

  void const_def(const ast::Binding& b, int loop_depth) {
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

  void declare(Kind k, const ast::Target& t) {
    check_new_name(t.name, t.loc);
    long n = 1;
    if (t.index) {
      n = integer(*t.index, Frame{}, "a vector size");
      if (n < 1 || n > limits::kMaxVectorSize)
        throw Error(start_loc(*t.index), "vector size " + std::to_string(n) + " of '" + t.name +
                                      "' is out of range (1 .. 1000000)");
    }
    std::vector<model::Symbol>& list = k == Kind::State ? m_.states : k == Kind::Control ? m_.controls : m_.params;
    Value v;
    v.vec = t.index != nullptr;
    int first = static_cast<int>(list.size());
    for (long i = 0; i < n; ++i) {
      std::string name = t.index ? elem_name(t.name, i) : t.name;
      Expr var = g_->variable(name);
      list.push_back({name, var, t.loc});
      v.elems.push_back(var);
      if (k == Kind::State) der_loc_.emplace_back();
    }
    Entry& e = define(t.name, t.loc, k == Kind::State ? Entry::What::State
                                     : k == Kind::Control ? Entry::What::Control : Entry::What::Param, v);
    e.first = first;
  }

  // let and output, scalar/vector or one element of a vector built by a loop.
  void let_def(const ast::Binding& b, int loop_depth, Entry::What w) {
    const ast::Target& t = b.target;
    const char* kw = w == Entry::What::Let ? "let" : "output";
    if (!t.index) {
      Value v = value(*b.value, Frame{});
      for (Expr e : v.elems) check_finite(e, b.value->loc, "the value");
      if (w == Entry::What::Output) {
        if (loop_depth > 0)
          throw Error(t.loc, "a whole output cannot be defined inside a for loop (define its "
                             "elements: output " + t.name + "[i] = ...)");
        define(t.name, t.loc, w, {}).first = static_cast<int>(m_.outputs.size());
        m_.outputs.push_back({t.name, v.elems, t.loc});
      } else {
        define(t.name, t.loc, w, v);
      }
      return;
    }
    if (loop_depth == 0)
      throw Error(t.loc, std::string("element definitions (") + kw + " " + t.name +
                             "[i] = ...) are only allowed inside a for loop");
    long i = integer(*t.index, Frame{}, "an index");
    if (i < 0 || i >= limits::kMaxVectorSize)
      throw Error(start_loc(*t.index), "index " + std::to_string(i) + " of '" + t.name + "' is out of range");
    Entry* e = find(t.name, Frame{});
    if (!e) {
      check_new_name(t.name, t.loc);
      e = &define(t.name, t.loc, w, {}, /*model_scope=*/true);
      e->open = true;
      e->value.vec = true;
      open_.push_back(t.name);
      if (w == Entry::What::Output) {
        e->first = static_cast<int>(m_.outputs.size());
        m_.outputs.push_back({t.name, {}, t.loc});
      }
    } else if (!e->open || e->what != w) {
      check_new_name(t.name, t.loc);  // reports the earlier definition
    }
    if (static_cast<long>(e->elem_locs.size()) <= i) {
      e->elem_locs.resize(i + 1);
      e->value.elems.resize(i + 1);
    }
    if (e->elem_locs[i].line != 0)
      throw Error(t.loc, "element " + elem_name(t.name, i) + " is defined twice (first at " +
                             to_string(e->elem_locs[i]) + ")");
    Expr v = scalar(*b.value, Frame{});
    check_finite(v, b.value->loc, "the value");
    e = find(t.name, Frame{});  // (scalar() cannot add entries, but stay safe)
    e->elem_locs[i] = t.loc;
    e->value.elems[i] = v;
  }

  void der(const ast::Binding& b) {
    const ast::Target& t = b.target;
    Entry& e = lookup(t.name, t.loc, Frame{});
    if (e.what != Entry::What::State)
      throw Error(t.loc, "der needs a state, but '" + t.name + "' is " + what_name(e.what));
    long i = 0;
    if (e.value.vec && !t.index)
      throw Error(t.loc, "'" + t.name + "' is a vector of states: write der " + t.name + "[i] = ...");
    if (!e.value.vec && t.index)
      throw Error(t.loc, "'" + t.name + "' is not a vector and cannot be indexed");
    if (t.index) {
      i = integer(*t.index, Frame{}, "an index");
      long n = static_cast<long>(e.value.elems.size());
      if (i < 0 || i >= n)
        throw Error(start_loc(*t.index), "index " + std::to_string(i) + " is out of range for '" + t.name +
                                      "' (elements 0.." + std::to_string(n - 1) + ")");
    }
    std::size_t k = static_cast<std::size_t>(e.first + i);
    std::string name = m_.states[k].name;
    if (der_loc_[k].line != 0)
      throw Error(t.loc, "der " + name + " is defined twice (first at " + to_string(der_loc_[k]) + ")");
    Expr v = scalar(*b.value, Frame{});
    check_finite(v, b.value->loc, "the derivative");
    der_loc_[k] = t.loc;
    if (der_.size() <= k) der_.resize(m_.states.size());
    der_[k] = v;
  }

  void independent(const Stmt& s) {
    const ast::Target& t = s.bindings[0].target;
    if (m_.independent)
      throw Error(s.loc, "the independent variable is already declared (at " +
                             to_string(m_.independent->loc) + ")");
    check_new_name(t.name, t.loc);
    const ast::Expr& rx = *s.bindings[0].value;
    Expr rate = scalar(rx, Frame{});
    if (g_->is_zero(rate))
      throw Error(start_loc(rx), "the rate of '" + t.name + "' is identically zero");
    check_finite(rate, rx.loc, "the rate");
    define(t.name, t.loc, Entry::What::Independent, one(rate));
    m_.independent = model::Independent{t.name, rate, s.loc};
  }

  void loop(const Stmt& s, int loop_depth) {
    const ast::Target& v = s.bindings[0].target;
    long lo = integer(*s.lo, Frame{}, "the loop start");
    long hi = integer(*s.hi, Frame{}, "the loop end");
    if (hi < lo - 1)
      throw Error(start_loc(*s.hi), "loop range " + std::to_string(lo) + ".." + std::to_string(hi) +
                                 " runs backwards (ranges are inclusive and count upwards)");
    check_new_name(v.name, v.loc);
    iterations_ += hi - lo + 1;
    if (iterations_ > limits::kMaxLoopIterations)
      throw Error(s.loc, "too many loop iterations (more than 1,000,000 in total)");
    for (long i = lo; i <= hi; ++i) {
      scopes_.emplace_back();
      Entry& e = scopes_.back()[v.name];
      e.what = Entry::What::LoopVar;
      e.value = one(g_->constant(static_cast<double>(i)));
      e.loc = v.loc;
      for (const Stmt& b : s.body) stmt(b, loop_depth + 1);
      scopes_.pop_back();
    }
    if (loop_depth == 0) close_vectors();
  }

  // At the end of an outermost loop, vectors built element by element are complete:
  // every element 0..max must have been defined.
  void close_vectors() {
    for (const std::string& n : open_) {
      Entry& e = scopes_.front()[n];
      for (std::size_t i = 0; i < e.elem_locs.size(); ++i)
        if (e.elem_locs[i].line == 0)
          throw Error(e.loc, "element " + elem_name(n, static_cast<long>(i)) + " of '" + n +
                                 "' is never defined (it has elements 0.." +
                                 std::to_string(e.elem_locs.size() - 1) + ")");
      e.open = false;
      if (e.what == Entry::What::Output) m_.outputs[e.first].values = e.value.elems;
    }
    open_.clear();
  }

  void finish() {
    if (m_.states.empty())
      throw Error(block_.name_loc, "model '" + m_.name + "' declares no states");
    der_.resize(m_.states.size());
    for (std::size_t k = 0; k < m_.states.size(); ++k)
      if (der_loc_[k].line == 0)
        throw Error(m_.states[k].loc, "state " + m_.states[k].name + " has no der equation");
    m_.xdot = der_;
    if (m_.independent)
      for (Expr& e : m_.xdot) e = g_->div(e, m_.independent->rate);
  }

  const ast::Block& block_;
  const std::map<std::string, double>& overrides_;
  std::set<std::string>& used_overrides_;
  long& iterations_;
  model::Model m_;
  sym::Graph* g_ = nullptr;
  std::deque<Scope> scopes_;  // front: the model; then one per loop iteration
  std::map<std::string, std::pair<SourceLoc, bool>> later_;  // name -> (loc, loop-local)
  std::vector<std::string> open_;
  std::vector<SourceLoc> der_loc_;
  std::vector<Expr> der_;
  std::map<std::pair<const Stmt*, std::vector<std::uint32_t>>, Value> memo_;
  int depth_ = 0;
  long steps_ = 0;
};

}  // namespace

std::vector<model::Model> elaborate(const ast::File& file, const std::string& file_name,
                                    const std::map<std::string, double>& overrides) {
  std::vector<model::Model> out;
  std::set<std::string> used;
  std::map<std::string, SourceLoc> names;
  long iterations = 0;
  for (const ast::Block& b : file.blocks) {
    if (b.kind != ast::Block::Kind::Model) continue;
    auto it = names.find(b.name);
    if (it != names.end())
      throw Error(b.name_loc, "model '" + b.name + "' is already defined (at " +
                                  to_string(it->second) + ")");
    names[b.name] = b.name_loc;
    out.push_back(ModelElaborator(b, overrides, used, iterations).run());
  }
  if (out.empty()) throw Error({file_name, 1, 1}, "no model in this file (expected 'model NAME ... end')");
  for (const auto& kv : overrides)
    if (!used.count(kv.first))
      throw Error({"<command line>", 0, 0}, "override -D " + kv.first + ": no const named '" +
                                                kv.first + "' in any model");
  return out;
}

}  // namespace rtigen::dsl
