#pragma once
// The per-stage data of a solver unit (ocp_perstage.c): the bound sides given by
// parameters, a weight per stage, what the shift moves; their layout, macros, C and
// the header's lines about them.
#include <nlohmann/json.hpp>
#include <string>

#include "emit/solver_layout.hpp"

namespace rtigen::emit {

// The bound sides given by parameters into L.pb_* (after the rows are laid out).
void lay_out_param_bounds(const ocp::Problem& P, SolverLayout& L);

// #define RTI_W_PER_STAGE, RTI_NBP, RTI_SHIFT_YREF, RTI_SHIFT_P (prefixed).
std::string perstage_macros(const SolverLayout& L);

// rti_param_bounds and its tables (prefixed), before ocp_perstage.c; its operation count
// into `ops`.
std::string param_bound_code(const SolverLayout& L, nlohmann::json& ops);

// The header's problem statement about them ("" when the file uses none).
std::string perstage_text(const SolverLayout& L);

}  // namespace rtigen::emit
