#pragma once
// The derivative rules of external function nodes (external.cpp), for derivative.cpp:
// an output's derivative is the user's Jacobian times its arguments' derivatives; the
// Jacobian's entries have none (a second derivative of user code is not available).
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::sym {

// Forward mode at External node e: sum_j J(i, j) dot[arg_j] over the active arguments.
// Throws std::invalid_argument for an ExternalJac node.
Expr external_forward(Graph& g, Expr e, const std::vector<Expr>& dot, const std::vector<char>& active);

// Reverse mode at External node e: bar[arg_j] += J(i, j) bar[e]. Throws for ExternalJac.
void external_reverse(Graph& g, Expr e, std::vector<Expr>& bar);

}  // namespace rtigen::sym
