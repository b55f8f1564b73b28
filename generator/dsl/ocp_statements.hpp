#pragma once
// Internal to the ocp / mhe elaboration (ocp_elaborate.cpp, mhe_elaborate.cpp): the
// scope their expressions see, a reader of one statement's words and expressions, and
// the statements both block kinds share.
#include <cmath>
#include <string>
#include <vector>

#include "dsl/ast.hpp"
#include "dsl/builtins.hpp"
#include "dsl/diagnostics.hpp"
#include "ocp/ocp.hpp"

namespace rtigen::dsl::ocp_detail {

using sym::Expr;
using Values = std::vector<Expr>;

// Expressions of an ocp block see the model's states, controls, parameters, constants
// and outputs (whole vectors, or one element with out[i]; those that read an integer
// control too), and `inf`.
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
        if (const model::Output* o = output(e.name)) {
          if (i < 0 || i >= static_cast<long>(o->values.size()))
            throw Error(e.loc, "index " + std::to_string(i) + " is out of range for output '" +
                                   e.name + "' of size " + std::to_string(o->values.size()));
          return {o->values[i]};
        }
        throw Error(e.loc, "unknown name '" + elem + "' in model '" + m_.name + "'");
      }
      case ast::Expr::Kind::Neg: return {g_.neg(scalar(*e.args.at(0)))};
      case ast::Expr::Kind::Binary: {
        if (!comparison_spelling(e.op).empty())
          throw Error(e.loc, "a comparison ('" + comparison_spelling(e.op) +
                                 "') is only allowed as the condition of if(cond, a, b)");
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
    for (const auto* list : {&m_.states, &m_.controls, &m_.params, &m_.algebraics})
      for (const model::Symbol& s : *list)
        if (s.name == n) return &s.var;
    return nullptr;
  }

  // an output, or one that reads the integer control (its bounds are convexified,
  // ocp_convexify.cpp; anything else on it is an error there)
  const model::Output* output(const std::string& n) const {
    if (const model::Output* o = m_.find_output(n)) return o;
    for (const model::Output& o : m_.gear_outputs)
      if (o.name == n) return &o;
    return nullptr;
  }

  Values name(const std::string& n, const SourceLoc& loc) const {
    if (n == "inf") return {g_.constant(1e300)};
    if (const Expr* s = symbol(n)) return {*s};
    auto c = m_.constants.find(n);
    if (c != m_.constants.end()) return {g_.constant(c->second)};
    if (const model::Output* o = output(n)) return o->values;
    // A vector symbol declared as om[4]: its elements in order.
    Values elems;
    for (long i = 0;; ++i) {
      const Expr* s = symbol(n + "[" + std::to_string(i) + "]");
      if (!s) break;
      elems.push_back(*s);
    }
    if (!elems.empty()) return elems;
    if (m_.integer_control && m_.integer_control->name == n)
      throw Error(loc, "'" + n + "' is an integer control convexified by model '" + m_.name +
                       "': an ocp or mhe block sees only its multipliers w_" + n);
    throw Error(loc, "unknown name '" + n + "': an ocp block sees the states, controls, "
                     "parameters, constants and outputs of model '" + m_.name + "'");
  }

  long index(const ast::Expr& e) const {
    double v = number(e);
    if (v != std::floor(v) || std::fabs(v) > 1e9) throw Error(e.loc, "an index must be an integer");
    return static_cast<long>(v);
  }

  Values call(const ast::Expr& e) const {
    auto t = m_.tables.find(e.name);
    if (t != m_.tables.end()) {
      if (e.args.size() != 1)
        throw Error(e.loc, "table " + e.name + " takes 1 argument, found " + std::to_string(e.args.size()));
      return {g_.table(t->second, scalar(*e.args[0]))};
    }
    for (const model::Model::External& x : m_.externals)
      if (x.name == e.name)
        throw Error(e.loc, "'" + e.name + "' is an external function of model '" + m_.name +
                               "': call it in the model (an output) and use that here");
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
    if (b->kind == Builtin::Kind::If) {
      const ast::Expr& c = *e.args[0];
      if (c.kind != ast::Expr::Kind::Binary || comparison_spelling(c.op).empty())
        throw Error(c.loc, "the condition of if() is a comparison: l < r, l > r, l <= r or l >= r");
      return {apply_if(g_, c.op, scalar(*c.args[0]), scalar(*c.args[1]), scalar(*e.args[1]),
                       scalar(*e.args[2]))};
    }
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
  // The word w, or a bare name spelled w (`per stage`, `shift references`): consumed.
  bool word_name(const char* w) {
    if (done()) return false;
    const ast::OcpItem& i = s_.items[k_];
    if (i.word == w || (i.expr && i.expr->kind == ast::Expr::Kind::Name && i.expr->name == w)) {
      ++k_;
      return true;
    }
    return false;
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

// horizon, integrator, bound, levenberg, precision: true when `st` was one of them.
bool common_statement(const ast::OcpStmt& st, Items& it, const Scope& sc, ocp::Problem& P,
                      bool& have_horizon);

// ocp_perstage.cpp: a bound's [lo, hi] (constants or expressions of the parameters),
// `per stage` after a stage weight, the `shift` statement.
void read_bound_range(const ast::Expr& re, const Scope& sc, const model::Model& m,
                      ocp::Constraint& c);
bool read_per_stage(Items& it, ocp::LeastSquares& ls, bool terminal);
void read_shift(Items& it, ocp::Problem& P);
// `rate u weight w` and `bound rate u in [lo, hi]` (rate_elaborate.cpp): true when `st`
// was one of them; an error in an mhe block.
bool rate_statement(const ast::OcpStmt& st, const Scope& sc, ocp::Problem& P);

ocp::Problem elaborate_mhe(const ast::Block& b, const model::Model& m);
// The rows an integer control by outer convexification adds to an ocp block (bounds
// 0 <= w_gear[k] <= 1, the equality sum_k w_gear[k] = 1), and its bounds that read the
// integer control rewritten as vanishing constraints, one row per value and side
// (ocp_convexify.cpp); an mhe block of such a model is refused, and so is any cost that
// reads the integer control.
void add_convexification(const ast::Block& b, ocp::Problem& P);

}  // namespace rtigen::dsl::ocp_detail
