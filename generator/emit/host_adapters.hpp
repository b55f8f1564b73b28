#pragma once
// The host-side descriptor's adapters (rtigen_interface.h) of a single-precision solver:
// the descriptor takes and gives doubles, the solver computes in float.
#include <string>

namespace rtigen::emit {

// The static functions placement .. get_state of <p>_interface.c, in the rti_ prefix,
// for an NMPC or (mhe) an MHE whose feedback reads `nu_applied` applied controls. They
// keep the solver at the start of an rti_host struct that adds a double copy of the
// stage get_state returns; the descriptor's memory_bytes is sizeof(rti_host).
std::string single_interface_text(bool mhe, int nu_applied);

}  // namespace rtigen::emit
