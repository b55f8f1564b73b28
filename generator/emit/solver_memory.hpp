#pragma once
// A solver's RAM: sizeof its struct, as the generator lays out the header it emitted
// (emit/struct_layout.hpp), for the header's <PREFIX>_MEMORY_BYTES and the report.
#include <nlohmann/json.hpp>
#include <string>

namespace rtigen::emit {

struct SolverMemory {
  std::string define;   // #define <PREFIX>_MEMORY_BYTES ..., for the end of the header
  nlohmann::json report;  // sizeof per ABI, the members by size
  long bytes_lp64 = 0;    // sizeof with 8-byte pointers (64-bit hosts)
};

// `header` is the solver's header text up to its struct and API; `prefix` the solver's;
// `precision` the name of the real type the header fixes ("double", "single").
SolverMemory solver_memory(const std::string& header, const std::string& prefix,
                           const std::string& precision);

}  // namespace rtigen::emit
