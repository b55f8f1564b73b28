#pragma once
// The input ranges of a solver (docs/dsl.md, "Declared ranges"): the range each
// parameter must lie in for set_params, and the plausibility range of each measured
// value (an NMPC's x0, an MHE's newest measurement), as the C tables ocp_rti.c and the
// phases read.
#include <optional>
#include <string>
#include <vector>

#include "ocp/ocp.hpp"

namespace rtigen::emit {

// One side of a range: a number, or none (then the table holds the default: no limit
// for a parameter, RTI_PLAUSIBLE_MAX for a measurement).
struct RangeTable {
  std::vector<std::optional<double>> lo, hi;
};

// How far beyond a state's hard bounds of the problem a measurement is still taken as
// plausible, in multiples of the bounds' scale (their width or magnitude, at least 1).
constexpr double kBoundWidening = 10.0;

RangeTable param_ranges(const ocp::Problem& P);
// The states' plausibility: the declared range, else the problem's hard bounds on the
// state widened by kBoundWidening, else none.
RangeTable state_plausibility(const ocp::Problem& P);

// The plausibility of each entry of a reference of `residual` (an NMPC's; an MHE's
// references are measurements: none): an entry that is a state takes the state's
// plausibility, else its bounds, soft ones too, widened by kBoundWidening; one that is a
// control its bounds widened; else none (RTI_PLAUSIBLE_MAX). An aim that far beyond what
// the problem allows is a unit or data fault, and a step toward it wrecks the plan.
RangeTable reference_plausibility(const ocp::Problem& P, const std::vector<sym::Expr>& residual);

// MHE: for each entry of the newest measurement y (the terminal residual), the state it
// is (-1: a function of the states, checked against RTI_PLAUSIBLE_MAX only).
std::vector<int> measured_states(const ocp::Problem& P);

// The C tables, to paste after ocp_recovery.c (which defines RTI_PLAUSIBLE_MAX) and
// before ocp_rti.c: rti_p_lo/hi (NPP), and rti_x_lo/hi (NX, an NMPC) or rti_y_lo/hi
// (NYN, an MHE: a measured entry that is a state takes that state's range), and
// rti_yref_lo/hi (NY), rti_yrefN_lo/hi (NYN).
std::string range_tables(const ocp::Problem& P);

}  // namespace rtigen::emit
