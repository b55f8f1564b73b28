#pragma once
// Symbolic differentiation: derivatives are new nodes of the same Graph, so they
// share subexpressions with the function and with each other.
#include <utility>
#include <vector>

#include "symbolic/graph.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::sym {

// Forward mode: the directional derivatives d(outputs)/d(vars) * seeds, where
// seeds[i] is the tangent of variable vars[i] (vars are Var nodes).
std::vector<Expr> forward(Graph& g, const std::vector<Expr>& outputs,
                          const std::vector<Expr>& vars, const std::vector<Expr>& seeds);

// Reverse mode: the gradient of sum_k weights[k] * outputs[k] with respect to vars.
std::vector<Expr> reverse(Graph& g, const std::vector<Expr>& outputs,
                          const std::vector<Expr>& weights, const std::vector<Expr>& vars);

// A sparse matrix of expressions in compressed column storage; the pattern holds
// only structural nonzeros (entries whose expression is not the constant 0).
struct SparseExprMatrix {
  Sparsity pattern;
  std::vector<Expr> nz;  // nonzeros in pattern order
  Expr at(int row, int col, const Graph& g) const;  // g.zero() if not stored
  std::vector<Expr> dense_column_major(const Graph& g) const;
};

// The Jacobian d f / d vars. Uses forward mode column by column or reverse mode row
// by row, whichever needs fewer sweeps over the structural pattern.
SparseExprMatrix jacobian(Graph& g, const std::vector<Expr>& f, const std::vector<Expr>& vars);

}  // namespace rtigen::sym
