#include "emit/solver_memory.hpp"

#include <algorithm>

#include "emit/kernel_text.hpp"
#include "emit/struct_layout.hpp"

namespace rtigen::emit {

SolverMemory solver_memory(const std::string& header, const std::string& prefix) {
  const std::string type = prefix + "_solver", single = upper(prefix) + "_SINGLE";
  long bytes[2][2];  // [single][4-byte pointers]
  StructLayout target;
  for (int s = 0; s < 2; ++s)
    for (int p = 0; p < 2; ++p) {
      Abi abi;
      abi.pointer_bytes = p ? 4 : 8;
      StructLayout l = struct_layout(header, type, abi, s ? std::vector<std::string>{single}
                                                          : std::vector<std::string>{});
      bytes[s][p] = l.bytes;
      if (!s && p) target = l;
    }
  auto num = [](long v) { return std::to_string(v) + "UL"; };
  SolverMemory m;
  // sizeof tests the type, not a macro: the header may fix the precision either way
  m.define = "/* sizeof(" + type + "), the RAM one solver takes, as the generator laid it out\n"
             " * (report.json lists it by member): with 8-byte pointers (64-bit hosts) or 4-byte\n"
             " * ones (Cortex-M), in double or single precision. */\n"
             "#define " + upper(prefix) + "_MEMORY_BYTES \\\n  (sizeof(" + prefix + "_real) == 4 \\\n"
             "   ? (sizeof(void *) == 4 ? " + num(bytes[1][1]) + " : " + num(bytes[1][0]) + ") \\\n"
             "   : (sizeof(void *) == 4 ? " + num(bytes[0][1]) + " : " + num(bytes[0][0]) + "))\n";
  std::vector<MemberSize> members = target.members;
  std::stable_sort(members.begin(), members.end(),
                   [](const MemberSize& a, const MemberSize& b) { return a.bytes > b.bytes; });
  nlohmann::json list = nlohmann::json::array();
  for (const MemberSize& ms : members) list.push_back({{"member", ms.name}, {"bytes", ms.bytes}});
  m.bytes_lp64[0] = bytes[0][0];
  m.bytes_lp64[1] = bytes[1][0];
  m.report = {{"struct", type},
              {"bytes", {{"double", {{"ilp32", bytes[0][1]}, {"lp64", bytes[0][0]}}},
                         {"single", {{"ilp32", bytes[1][1]}, {"lp64", bytes[1][0]}}}}},
              {"members_ilp32_double", list}};
  return m;
}

}  // namespace rtigen::emit
