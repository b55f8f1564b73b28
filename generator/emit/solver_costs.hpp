#pragma once
// Costs beyond least squares (ocp::CostTerm, `minimize [terminal] [linear] E`): checked and
// laid out (lay_out_costs), and the C functions and tables the template ocp_costs.c reads
// (cost_functions).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ocp/ocp.hpp"

namespace rtigen::emit {

struct SolverLayout;

// The sum of the stage terms over [x; u] (or of the terminal ones over x): its gradient,
// and the Hessian over the variables it touches (support: indices into [x; u]), column-
// major support x support. A linear term has no Hessian.
struct CostLayout {
  bool present = false;
  std::vector<sym::Expr> grad;
  std::vector<int> support;
  std::vector<sym::Expr> hess;
};

// Checks every cost term (file:line:col errors); a linear stage term in the controls alone
// with a constant gradient joins L.lin (sized by then), the others L.cost or L.costN.
void lay_out_costs(const ocp::Problem& P, SolverLayout& L);

// RTI_STAGE_COST, RTI_TERM_COST, RTI_NCS, RTI_NCSN, the supports and the functions
// <p>_stage_cost(x, u, p, g[, H]) and <p>_term_cost(x, p, g[, H]).
std::string cost_functions(const SolverLayout& L, nlohmann::json& ops);

// The header's lines on the cost terms, each with its file line (where), "" without any.
std::string cost_text(const ocp::Problem& P,
                      const std::function<std::string(const diag::SourceLoc&)>& where);

}  // namespace rtigen::emit
