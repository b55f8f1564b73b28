#pragma once
// Evaluates a Graph on any scalar type with the usual arithmetic and math functions
// found by argument-dependent lookup (double, ceres::Jet, ...). The test suite runs
// it on Jets: forward-mode AD that shares no code with our differentiation.
#include <cmath>
#include <stdexcept>
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::sym {

// A piecewise polynomial at `a` in T's arithmetic (a Jet carries the derivative along):
// the segment found by comparisons, as PiecewisePoly::eval does on doubles.
template <class T>
T eval_table(const PiecewisePoly& t, const T& a) {
  const double lo = t.x.front(), hi = t.x.back();
  T v = a;
  if (a < T(lo) || a > T(hi)) {
    if (t.outside == Outside::Zero) return T(0.0);
    if (t.outside == Outside::Clamp) return T(t.eval(a < T(lo) ? lo : hi));
  }
  int s = 0, e = t.segments();
  while (e - s > 1) {
    const int mid = (s + e) / 2;
    if (v < T(t.x[mid])) e = mid;
    else s = mid;
  }
  const T d = v - T(t.x[s]);
  T r = T(0.0);
  for (int k = t.degree; k >= 0; --k) r = r * d + T(t.c[static_cast<size_t>(s) * (t.degree + 1) + k]);
  return r;
}

// variable_values[i] is the value of variable index i (size >= g.num_variables(),
// unused entries may hold anything). Returns one value per output.
template <class T>
std::vector<T> evaluate(const Graph& g, const std::vector<Expr>& outputs,
                        const std::vector<T>& variable_values) {
  using std::acos; using std::asin; using std::atan; using std::atan2; using std::cos;
  using std::exp; using std::log; using std::pow; using std::sin; using std::sqrt;
  using std::tan; using std::tanh;
  std::uint32_t top = 0;
  for (Expr o : outputs) top = o.id > top ? o.id : top;
  std::vector<T> v(top + 1);
  for (std::uint32_t i = 0; i <= top; ++i) {
    const Node& n = g.node(Expr{i});
    const T* a = n.a.id < i ? &v[n.a.id] : nullptr;
    const T* b = n.b.id < i ? &v[n.b.id] : nullptr;
    const T* c = n.c.id < i ? &v[n.c.id] : nullptr;
    switch (n.op) {
      case Op::Const: v[i] = T(n.value); break;
      case Op::Var: v[i] = variable_values.at(n.ivalue); break;
      case Op::Add: v[i] = *a + *b; break;
      case Op::Sub: v[i] = *a - *b; break;
      case Op::Mul: v[i] = *a * *b; break;
      case Op::Div: v[i] = *a / *b; break;
      case Op::Neg: v[i] = -*a; break;
      case Op::Sq: v[i] = *a * *a; break;
      case Op::PowInt: {
        int k = n.ivalue < 0 ? -n.ivalue : n.ivalue;
        T r = T(1.0);
        for (int j = 0; j < k; ++j) r = r * *a;
        v[i] = n.ivalue < 0 ? T(1.0) / r : r;
        break;
      }
      case Op::Pow: v[i] = pow(*a, *b); break;
      case Op::Sin: v[i] = sin(*a); break;
      case Op::Cos: v[i] = cos(*a); break;
      case Op::Tan: v[i] = tan(*a); break;
      case Op::Asin: v[i] = asin(*a); break;
      case Op::Acos: v[i] = acos(*a); break;
      case Op::Atan: v[i] = atan(*a); break;
      case Op::Atan2: v[i] = atan2(*a, *b); break;
      case Op::Exp: v[i] = exp(*a); break;
      case Op::Log: v[i] = log(*a); break;
      case Op::Sqrt: v[i] = sqrt(*a); break;
      case Op::Tanh: v[i] = tanh(*a); break;
      case Op::Table: v[i] = eval_table(g.table_data(n.ivalue), *a); break;
      case Op::Select: v[i] = (n.ivalue ? *a >= T(0.0) : *a > T(0.0)) ? *b : *c; break;
      case Op::ExtArg: v[i] = T(0.0); break;  // a link of an argument list, no value
      case Op::External:
      case Op::ExternalJac:
        throw std::runtime_error("the external function '" + g.external_data(n.ivalue).name +
                                 "' cannot be evaluated by rtigen (it is C code of the user's)");
    }
  }
  std::vector<T> out;
  out.reserve(outputs.size());
  for (Expr o : outputs) out.push_back(v[o.id]);
  return out;
}

}  // namespace rtigen::sym
