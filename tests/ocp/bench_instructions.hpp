// Shared by bench_rti and bench_vehicle: the instructions per prepare and feedback of the
// solvers they time, beside their wall-clock tables. The counts have one source,
// tests/embedded/instructions.py (ctest bench.instructions_x86_arm, the benches' fixture
// bench_instructions): the closed-loop harnesses of tests/embedded at x86-64 gcc -O2 and
// -O3 under callgrind, the Cortex-M7 in double and the Cortex-M4F in single under QEMU,
// means over samples 2 .. 11 (its "samples"). Its JSON (build/bench_instructions.json)
// names each solver by its generated prefix (vehicle_nmpc, vehicle_est, pendulum_swingup,
// crane_nmpc).
#pragma once
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bench {

namespace detail {
// an integer count or "-" (null: that target's run wrote no count)
inline std::string count_text(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (!v.is_number()) return "-";
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.2f", v.get<double>());
  return ratio;
}
}  // namespace detail

// Prints FILE's rows for `solvers` (instructions.py's names) as a table, and in one line
// each what is missing (no file, not its JSON, solvers it has no counts for) with the
// command that makes it; never fails. Returns {"file", "rows", "missing"} for the
// bench's JSON: the rows as instructions.py wrote them.
inline nlohmann::json instruction_report(const std::string& file, const std::vector<std::string>& solvers) {
  const char* make = "make it with `ctest -R bench.instructions_x86_arm` in the build directory "
                     "(needs valgrind, arm-none-eabi-gcc, qemu-system-arm)";
  nlohmann::json out = {{"file", file}, {"rows", nlohmann::json::array()}, {"missing", nlohmann::json::array()}};
  std::ifstream in(file);
  if (!in) {
    std::printf("instruction counts: no %s; %s\n", file.c_str(), make);
    out["missing"] = solvers;
    return out;
  }
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("instructions") || !doc["instructions"].is_array()) {
    std::printf("instruction counts: %s is not instructions.py's JSON; %s\n", file.c_str(), make);
    out["missing"] = solvers;
    return out;
  }
  for (const std::string& s : solvers) {
    bool found = false;
    for (const nlohmann::json& r : doc["instructions"])
      if (r.is_object() && r.value("solver", "") == s) {
        out["rows"].push_back(r);
        found = true;
      }
    if (!found) out["missing"].push_back(s);
  }
  if (!out["rows"].empty()) {
    const nlohmann::json& k = doc.contains("samples") ? doc["samples"] : nlohmann::json();
    const std::string over = k.is_array() && k.size() == 2 ? detail::count_text(k[0]) + " .. " + detail::count_text(k[1])
                                                          : "2 .. 11";
    std::printf("instructions per call (%s: tests/embedded's closed loops, mean over samples %s)\n", file.c_str(),
                over.c_str());
    std::printf("%-18s %-9s %12s %12s %6s %17s %17s\n", "solver", "call", "x86 -O2", "x86 -O3", "O2/O3",
                "Cortex-M7 (QEMU)", "M4F single (QEMU)");
    for (const nlohmann::json& r : out["rows"]) {
      auto field = [&](const char* k) { return detail::count_text(r.contains(k) ? r[k] : nlohmann::json()); };
      std::printf("%-18s %-9s %12s %12s %6s %17s %17s\n", r.value("solver", "").c_str(), r.value("call", "").c_str(),
                  field("x86_O2").c_str(), field("x86_O3").c_str(), field("O2_over_O3").c_str(),
                  field("cortex_m7").c_str(), field("cortex_m4f_single").c_str());
    }
  }
  if (!out["missing"].empty()) {
    std::vector<std::string> measured;
    for (const nlohmann::json& r : doc["instructions"]) {
      const std::string s = r.is_object() ? r.value("solver", "") : "";
      if (!s.empty() && std::find(measured.begin(), measured.end(), s) == measured.end()) measured.push_back(s);
    }
    std::string names, has;
    for (const auto& s : out["missing"]) names += (names.empty() ? "" : ", ") + s.get<std::string>();
    for (const auto& s : measured) has += (has.empty() ? "" : ", ") + s;
    std::printf("instruction counts: none for %s in %s (instructions.py measures tests/embedded's "
                "loops: %s)\n", names.c_str(), file.c_str(), has.empty() ? "none in this file" : has.c_str());
  }
  return out;
}

}  // namespace bench
