#pragma once
// An expression with one variable replaced by a constant: the per-value rebuild of the
// outer convexification (elaborate_convexify.cpp), used for the dynamics and for the
// bounds an ocp block convexifies as vanishing constraints (ocp_convexify.cpp).
#include <vector>

#include "symbolic/graph.hpp"

namespace rtigen::dsl {

// `roots` with variable `v` replaced by the constant `c`: the nodes that depend on v are
// rebuilt (through the Graph's builders, so Selects on v fold to their entry), the
// others are shared.
std::vector<sym::Expr> substitute_value(sym::Graph& g, const std::vector<sym::Expr>& roots,
                                        sym::Expr v, double c);

}  // namespace rtigen::dsl
