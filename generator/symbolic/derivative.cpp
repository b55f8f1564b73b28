#include "symbolic/derivative.hpp"

#include <stdexcept>

#include "symbolic/external.hpp"

namespace rtigen::sym {

namespace {

// Local partial derivatives of node `e` with respect to its operands, as new nodes.
// Forward and reverse mode both use these, so each rule is written once.
struct Partials {
  Expr da, db;
};

Partials local_partials(Graph& g, Expr e) {
  const Node n = g.node(e);  // copy: g grows below
  const Expr a = n.a, b = n.b;
  switch (n.op) {
    case Op::Add: return {g.one(), g.one()};
    case Op::Sub: return {g.one(), g.constant(-1.0)};
    case Op::Mul: return {b, a};
    case Op::Div: {
      Expr inv = g.div(g.one(), b);
      return {inv, g.neg(g.div(e, b))};  // d(a/b)/db = -(a/b)/b
    }
    case Op::Neg: return {g.constant(-1.0), g.zero()};
    case Op::Sq: return {g.mul(g.constant(2.0), a), g.zero()};
    case Op::PowInt:
      return {g.mul(g.constant(n.ivalue), g.powi(a, n.ivalue - 1)), g.zero()};
    case Op::Pow: {
      // d/da a^b = b a^(b-1); d/db a^b = a^b log(a) (only needed when b varies).
      Expr da = g.mul(b, g.pow(a, g.sub(b, g.one())));
      Expr db = g.is_const(b) ? g.zero() : g.mul(e, g.unary(Op::Log, a));
      return {da, db};
    }
    case Op::Sin: return {g.unary(Op::Cos, a), g.zero()};
    case Op::Cos: return {g.neg(g.unary(Op::Sin, a)), g.zero()};
    case Op::Tan: return {g.add(g.one(), g.sq(e)), g.zero()};
    case Op::Asin:
      return {g.div(g.one(), g.unary(Op::Sqrt, g.sub(g.one(), g.sq(a)))), g.zero()};
    case Op::Acos:
      return {g.neg(g.div(g.one(), g.unary(Op::Sqrt, g.sub(g.one(), g.sq(a))))), g.zero()};
    case Op::Atan: return {g.div(g.one(), g.add(g.one(), g.sq(a))), g.zero()};
    case Op::Atan2: {
      // atan2(a, b): d/da = b / (a^2 + b^2), d/db = -a / (a^2 + b^2)
      Expr r2 = g.add(g.sq(a), g.sq(b));
      return {g.div(b, r2), g.neg(g.div(a, r2))};
    }
    case Op::Exp: return {e, g.zero()};
    case Op::Log: return {g.div(g.one(), a), g.zero()};
    case Op::Sqrt: return {g.div(g.constant(0.5), e), g.zero()};
    case Op::Tanh: return {g.sub(g.one(), g.sq(e)), g.zero()};
    case Op::Table: {
      const int d = g.derivative_table(n.ivalue);
      return {d < 0 ? g.zero() : g.table(d, a), g.zero()};
    }
    case Op::Select:  // forward and reverse treat it themselves (no product with 0/1)
    case Op::ExtArg:  // and these (external.hpp)
    case Op::External:
    case Op::ExternalJac:
    case Op::Const:
    case Op::Var: break;
  }
  return {g.zero(), g.zero()};
}

std::uint32_t top_of(const std::vector<Expr>& v) {
  std::uint32_t top = 0;
  for (Expr e : v) top = e.id > top ? e.id : top;
  return top;
}

void check_vars(const Graph& g, const std::vector<Expr>& vars) {
  for (Expr v : vars)
    if (g.node(v).op != Op::Var) throw std::invalid_argument("differentiation w.r.t. a non-variable");
}

}  // namespace

std::vector<Expr> forward(Graph& g, const std::vector<Expr>& outputs,
                          const std::vector<Expr>& vars, const std::vector<Expr>& seeds) {
  check_vars(g, vars);
  if (vars.size() != seeds.size()) throw std::invalid_argument("forward: seeds size");
  const std::uint32_t top = top_of(outputs);
  std::vector<Expr> dot(top + 1, g.zero());
  std::vector<char> active(top + 1, 0);
  for (size_t k = 0; k < vars.size(); ++k)
    if (vars[k].id <= top) {
      dot[vars[k].id] = seeds[k];
      active[vars[k].id] = !g.is_zero(seeds[k]);
    }
  for (std::uint32_t i = 0; i <= top; ++i) {
    const Node n = g.node(Expr{i});
    int ar = op_arity(n.op);
    if (ar == 0) continue;
    if (n.op == Op::ExtArg) {  // an argument list is active if an argument is
      active[i] = active[n.a.id] || active[n.b.id];
      continue;
    }
    if (n.op == Op::External || n.op == Op::ExternalJac) {
      if (!active[n.a.id]) continue;
      dot[i] = external_forward(g, Expr{i}, dot, active);
      active[i] = !g.is_zero(dot[i]);
      continue;
    }
    if (n.op == Op::Select) {  // the chosen branch's derivative (the condition's is 0)
      if (!active[n.b.id] && !active[n.c.id]) continue;
      dot[i] = g.select(n.a, dot[n.b.id], dot[n.c.id], n.ivalue != 0);
      active[i] = !g.is_zero(dot[i]);
      continue;
    }
    bool act_a = active[n.a.id] != 0, act_b = ar == 2 && active[n.b.id] != 0;
    if (!act_a && !act_b) continue;
    Partials p = local_partials(g, Expr{i});
    Expr t = g.zero();
    if (act_a) t = g.add(t, g.mul(p.da, dot[n.a.id]));
    if (act_b) t = g.add(t, g.mul(p.db, dot[n.b.id]));
    dot[i] = t;
    active[i] = !g.is_zero(t);
  }
  std::vector<Expr> out;
  out.reserve(outputs.size());
  for (Expr o : outputs) out.push_back(dot[o.id]);
  return out;
}

std::vector<Expr> reverse(Graph& g, const std::vector<Expr>& outputs,
                          const std::vector<Expr>& weights, const std::vector<Expr>& vars) {
  check_vars(g, vars);
  if (outputs.size() != weights.size()) throw std::invalid_argument("reverse: weights size");
  const std::uint32_t top = top_of(outputs);
  std::vector<Expr> bar(top + 1, g.zero());
  for (size_t k = 0; k < outputs.size(); ++k)
    bar[outputs[k].id] = g.add(bar[outputs[k].id], weights[k]);
  for (std::uint32_t i = top + 1; i-- > 0;) {
    if (g.is_zero(bar[i])) continue;
    const Node n = g.node(Expr{i});
    int ar = op_arity(n.op);
    if (ar == 0) continue;
    if (n.op == Op::ExtArg) continue;  // External's adjoint goes to the arguments
    if (n.op == Op::External || n.op == Op::ExternalJac) {
      external_reverse(g, Expr{i}, bar);
      continue;
    }
    if (n.op == Op::Select) {  // the adjoint goes to the chosen branch only
      const bool ge = n.ivalue != 0;
      bar[n.b.id] = g.add(bar[n.b.id], g.select(n.a, bar[i], g.zero(), ge));
      bar[n.c.id] = g.add(bar[n.c.id], g.select(n.a, g.zero(), bar[i], ge));
      continue;
    }
    Partials p = local_partials(g, Expr{i});
    bar[n.a.id] = g.add(bar[n.a.id], g.mul(p.da, bar[i]));
    if (ar == 2) bar[n.b.id] = g.add(bar[n.b.id], g.mul(p.db, bar[i]));
  }
  std::vector<Expr> grad;
  grad.reserve(vars.size());
  for (Expr v : vars) grad.push_back(v.id <= top ? bar[v.id] : g.zero());
  return grad;
}

Expr SparseExprMatrix::at(int row, int col, const Graph& g) const {
  int k = pattern.index(row, col);
  return k < 0 ? g.zero() : nz[k];
}

std::vector<Expr> SparseExprMatrix::dense_column_major(const Graph& g) const {
  std::vector<Expr> d(static_cast<size_t>(pattern.rows) * pattern.cols, g.zero());
  for (int j = 0; j < pattern.cols; ++j)
    for (int k = pattern.colptr[j]; k < pattern.colptr[j + 1]; ++k)
      d[static_cast<size_t>(j) * pattern.rows + pattern.rowind[k]] = nz[k];
  return d;
}

SparseExprMatrix jacobian(Graph& g, const std::vector<Expr>& f, const std::vector<Expr>& vars) {
  check_vars(g, vars);
  const int rows = static_cast<int>(f.size()), cols = static_cast<int>(vars.size());
  Sparsity dep = dependency_pattern(g, f, vars);
  std::vector<Expr> dense(static_cast<size_t>(rows) * cols, g.zero());
  // Count the sweeps each mode needs: a forward sweep per column that f depends on, a
  // reverse sweep per row that depends on anything.
  int active_cols = 0, active_rows = 0;
  std::vector<char> row_active(rows, 0);
  for (int j = 0; j < cols; ++j) {
    if (dep.colptr[j + 1] > dep.colptr[j]) ++active_cols;
    for (int k = dep.colptr[j]; k < dep.colptr[j + 1]; ++k) row_active[dep.rowind[k]] = 1;
  }
  for (char r : row_active) active_rows += r;
  if (active_cols <= active_rows) {
    for (int j = 0; j < cols; ++j) {
      if (dep.colptr[j + 1] == dep.colptr[j]) continue;
      std::vector<Expr> seeds(cols, g.zero());
      seeds[j] = g.one();
      std::vector<Expr> col = forward(g, f, vars, seeds);
      for (int i = 0; i < rows; ++i) dense[static_cast<size_t>(j) * rows + i] = col[i];
    }
  } else {
    for (int i = 0; i < rows; ++i) {
      if (!row_active[i]) continue;
      std::vector<Expr> w(rows, g.zero());
      w[i] = g.one();
      std::vector<Expr> row = reverse(g, f, w, vars);
      for (int j = 0; j < cols; ++j) dense[static_cast<size_t>(j) * rows + i] = row[j];
    }
  }
  // Keep only entries that did not simplify to the constant 0.
  std::vector<bool> mask(dense.size());
  for (size_t k = 0; k < dense.size(); ++k) mask[k] = !g.is_zero(dense[k]);
  SparseExprMatrix J;
  J.pattern = Sparsity::from_dense_mask(rows, cols, mask);
  for (size_t k = 0; k < dense.size(); ++k)
    if (mask[k]) J.nz.push_back(dense[k]);
  return J;
}

}  // namespace rtigen::sym
