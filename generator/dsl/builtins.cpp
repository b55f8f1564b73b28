// Function tables (see builtins.hpp and the Functions section of docs/dsl.md).
#include "dsl/builtins.hpp"

#include <cmath>
#include <stdexcept>

namespace rtigen::dsl {
namespace {

using K = Builtin::Kind;
const Builtin kBuiltins[] = {
    {"sin", 1, K::Unary, sym::Op::Sin},   {"cos", 1, K::Unary, sym::Op::Cos},
    {"tan", 1, K::Unary, sym::Op::Tan},   {"asin", 1, K::Unary, sym::Op::Asin},
    {"acos", 1, K::Unary, sym::Op::Acos}, {"atan", 1, K::Unary, sym::Op::Atan},
    {"exp", 1, K::Unary, sym::Op::Exp},   {"log", 1, K::Unary, sym::Op::Log},
    {"sqrt", 1, K::Unary, sym::Op::Sqrt}, {"tanh", 1, K::Unary, sym::Op::Tanh},
    {"atan2", 2, K::Atan2, sym::Op::Atan2},
    {"sabs", 2, K::Sabs, sym::Op::Sqrt},  {"smax", 3, K::Smax, sym::Op::Sqrt},
    {"smin", 3, K::Smin, sym::Op::Sqrt},  {"sum", 1, K::Sum, sym::Op::Add},
    {"smooth_abs", 2, K::Sabs, sym::Op::Sqrt},
    // piecewise: exact, with a kink (docs/dsl.md: the non-smoothness warning)
    {"abs", 1, K::Abs, sym::Op::Select},  {"fabs", 1, K::Abs, sym::Op::Select},
    {"min", 2, K::Min, sym::Op::Select},  {"fmin", 2, K::Min, sym::Op::Select},
    {"max", 2, K::Max, sym::Op::Select},  {"fmax", 2, K::Max, sym::Op::Select},
    {"if", 3, K::If, sym::Op::Select},
};

double f_sign(const double* a) { return a[0] > 0 ? 1.0 : a[0] < 0 ? -1.0 : 0.0; }
double f_floor(const double* a) { return std::floor(a[0]); }
double f_ceil(const double* a) { return std::ceil(a[0]); }
double f_round(const double* a) { return std::round(a[0]); }
double f_fmod(const double* a) { return std::fmod(a[0], a[1]); }

const NonSmooth kNonSmooth[] = {
    {"sign", 1, "use tanh(x/eps) or x/sabs(x, eps)", f_sign},
    {"floor", 1, "it has no smooth stand-in: reformulate, or use it on constants only", f_floor},
    {"ceil", 1, "it has no smooth stand-in: reformulate, or use it on constants only", f_ceil},
    {"round", 1, "it has no smooth stand-in: reformulate, or use it on constants only", f_round},
    {"fmod", 2, "it has no smooth stand-in: reformulate, or use it on constants only", f_fmod},
};

}  // namespace

const Builtin* find_builtin(const std::string& name) {
  for (const Builtin& b : kBuiltins)
    if (name == b.name) return &b;
  return nullptr;
}

sym::Expr apply_builtin(sym::Graph& g, const Builtin& b, const std::vector<sym::Expr>& a) {
  switch (b.kind) {
    case K::Unary: return g.unary(b.op, a[0]);
    case K::Atan2: return g.binary(sym::Op::Atan2, a[0], a[1]);
    case K::Sabs: return g.unary(sym::Op::Sqrt, g.add(g.sq(a[0]), g.sq(a[1])));
    case K::Smax:
    case K::Smin: {
      sym::Expr root = g.unary(sym::Op::Sqrt, g.add(g.sq(g.sub(a[0], a[1])), g.sq(a[2])));
      sym::Expr ab = g.add(a[0], a[1]);
      return g.mul(g.constant(0.5), b.kind == K::Smax ? g.add(ab, root) : g.sub(ab, root));
    }
    // abs(x) = if(x > 0, x, -x), min(a, b) = if(a - b > 0, b, a), max = if(a - b > 0, a, b)
    case K::Abs: return g.select(a[0], a[0], g.neg(a[0]));
    case K::Min: return g.select(g.sub(a[0], a[1]), a[1], a[0]);
    case K::Max: return g.select(g.sub(a[0], a[1]), a[0], a[1]);
    case K::If: throw std::logic_error("apply_builtin: if() goes through apply_if");
    case K::Sum: break;
  }
  // Sum takes a vector; callers add its elements themselves.
  sym::Expr s = a[0];
  for (std::size_t i = 1; i < a.size(); ++i) s = g.add(s, a[i]);
  return s;
}

sym::Expr apply_if(sym::Graph& g, char op, sym::Expr l, sym::Expr r, sym::Expr a, sym::Expr b) {
  switch (op) {
    case '>': return g.select(g.sub(l, r), a, b);
    case 'g': return g.select(g.sub(l, r), a, b, true);
    case '<': return g.select(g.sub(r, l), a, b);
    case 'l': return g.select(g.sub(r, l), a, b, true);
    default: throw std::logic_error("apply_if: not a comparison");
  }
}

std::string comparison_spelling(char op) {
  switch (op) {
    case '<': return "<";
    case '>': return ">";
    case 'l': return "<=";
    case 'g': return ">=";
    default: return "";
  }
}

const NonSmooth* find_nonsmooth(const std::string& name) {
  for (const NonSmooth& n : kNonSmooth)
    if (name == n.name) return &n;
  return nullptr;
}

bool is_builtin_name(const std::string& name) {
  return name == "pi" || find_builtin(name) || find_nonsmooth(name);
}

std::vector<std::string> builtin_function_names() {
  std::vector<std::string> out;
  for (const Builtin& b : kBuiltins) out.push_back(b.name);
  for (const NonSmooth& n : kNonSmooth) out.push_back(n.name);
  return out;
}

}  // namespace rtigen::dsl
