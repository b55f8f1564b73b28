#pragma once
// The run-time rounding of an integer control treated by outer convexification
// (docs/dsl.md, "Integer controls by outer convexification"): the header's declarations
// and the source's definitions, empty for a model without one.
#include <string>

#include "emit/solver_layout.hpp"

namespace rtigen::emit {

std::string rounding_header(const SolverLayout& L);
std::string rounding_source(const SolverLayout& L);

}  // namespace rtigen::emit
