#pragma once
// The generator's guard rail on a solver's RAM (docs/dsl.md, "Limits of a solver"): a
// solver whose struct is larger than the limit (`rtigen --max-memory`, default 64 MiB)
// is refused with an error at the statement that drives its size.
#include <string>

#include "ocp/ocp.hpp"

namespace rtigen::emit {

constexpr long kDefaultMaxMemory = 64L << 20;  // 64 MiB

// Throws diag::Error when bytes > limit: at the integrator's `steps` when one step per
// interval would fit, else at the horizon's N (with the largest N that fits), else, when
// no horizon fits, at the block. `bytes` is solver_bytes(P).
void check_solver_memory(const ocp::Problem& P, long bytes, long limit);

// "20.8 GiB", "64 MiB", "512 bytes": a size for messages and the CLI's report.
std::string human_bytes(long bytes);

// "64M", "1G", "500k", "123456" (a byte count with an optional binary suffix k, M, G),
// into bytes; false for anything else or a count that is not positive.
bool parse_byte_count(const std::string& text, long& bytes);

}  // namespace rtigen::emit
