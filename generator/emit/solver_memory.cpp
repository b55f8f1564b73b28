#include "emit/solver_memory.hpp"

#include <algorithm>

#include "emit/kernel_text.hpp"
#include "emit/struct_layout.hpp"

namespace rtigen::emit {

SolverMemory solver_memory(const std::string& header, const std::string& prefix,
                           const std::string& precision) {
  const std::string type = prefix + "_solver";
  long bytes[2];  // [4-byte pointers]
  StructLayout target;
  for (int p = 0; p < 2; ++p) {
    Abi abi;
    abi.pointer_bytes = p ? 4 : 8;
    StructLayout l = struct_layout(header, type, abi);
    bytes[p] = l.bytes;
    if (p) target = l;
  }
  auto num = [](long v) { return std::to_string(v) + "UL"; };
  SolverMemory m;
  // the header fixes the real type (the generator's precision): only the pointers vary
  m.define = "/* sizeof(" + type + "), the RAM one solver takes, as the generator laid it out\n"
             " * (report.json lists it by member), in " + precision + " precision: with 4-byte\n"
             " * pointers (Cortex-M) or 8-byte ones (64-bit hosts). */\n"
             "#define " + upper(prefix) + "_MEMORY_BYTES (sizeof(void *) == 4 ? " + num(bytes[1]) +
             " : " + num(bytes[0]) + ")\n";
  std::vector<MemberSize> members = target.members;
  std::stable_sort(members.begin(), members.end(),
                   [](const MemberSize& a, const MemberSize& b) { return a.bytes > b.bytes; });
  nlohmann::json list = nlohmann::json::array();
  for (const MemberSize& ms : members) list.push_back({{"member", ms.name}, {"bytes", ms.bytes}});
  m.bytes_lp64 = bytes[0];
  m.report = {{"struct", type},
              {"precision", precision},
              {"bytes", {{"ilp32", bytes[1]}, {"lp64", bytes[0]}}},
              {"members_ilp32", list}};
  return m;
}

}  // namespace rtigen::emit
