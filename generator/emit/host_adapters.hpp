#pragma once
// The static adapters of a solver's host-side descriptor (<p>_interface.c,
// rtigen_interface.h): the descriptor takes and gives doubles; a single-precision solver
// computes in float, and its adapters round on the way in and widen on the way out.
#include <string>

#include "model/precision.hpp"

namespace rtigen::emit {

// placement .. get_stats in the rti_ prefix, for an NMPC or (mhe) an MHE whose feedback
// reads `nu_applied` applied controls. In single they keep the solver at the start of an
// rti_host struct that adds the double copy of the stage get_state returns; the
// descriptor's memory_bytes is then sizeof(rti_host).
std::string interface_text(bool mhe, model::Precision precision, int nu_applied);

}  // namespace rtigen::emit
