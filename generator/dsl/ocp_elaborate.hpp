#pragma once
// Elaboration of ocp (and, in its issue, mhe) blocks: statements of words and
// expressions into rtigen::ocp::Problem, against the already elaborated models.
#include <vector>

#include "diagnostics/error_list.hpp"
#include "dsl/ast.hpp"
#include "ocp/ocp.hpp"

namespace rtigen::dsl {

// The problems point into `models`, which must outlive them and not move. The first
// error of each block goes to `errors` (the next block is still elaborated); the result
// is complete only if `errors` stays empty.
std::vector<ocp::Problem> elaborate_problems(const ast::File& file,
                                             const std::vector<model::Model>& models,
                                             diag::ErrorList& errors);

}  // namespace rtigen::dsl
