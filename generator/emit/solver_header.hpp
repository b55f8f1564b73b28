#pragma once
// The two headers of a solver unit: <p>.h, the documented API only (sizes, statuses,
// the calls with their arguments, layouts, phases and what each status leaves), and
// <p>_internal.h, the kernels' types and the solver struct, which <p>.h includes at its
// end so that the struct can be allocated statically (sizeof) while its members stay
// out of the API.
#include <string>

#include "emit/solver_layout.hpp"

namespace rtigen::emit {

std::string public_header(const SolverLayout& L);
// `integrator_types`: the integrator emitter's types (its structs live in the solver's).
std::string internal_header(const SolverLayout& L, const std::string& integrator_types);

}  // namespace rtigen::emit
