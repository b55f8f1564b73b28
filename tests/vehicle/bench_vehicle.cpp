// Table 3 of the paper on our solvers: the paper's scenario (scenarios/icy_obstacles.toml)
// run in closed loop at 1 and at 2 solver threads; per run the NMPC's and the MHE's
// prepare / feedback times (median, p99, max over the 190 samples), the preparation
// speedup of 2 threads over 1, and the paper's figures beside them (VEHICLE.md's reading
// of its garbled Table 3: NMPC prepare 5.8 ms, feedback 15.2 ms; MHE prepare 5.0 ms,
// feedback 16.6 ms; 2-thread speedup 1.43 both, on a 2.8 GHz Intel i7 mobile CPU).
// Writes the JSON to argv[1] (default bench_vehicle.json) and prints the table.
#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "closed_loop.hpp"
#include "registry.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"
#include "summary.hpp"
#include "timing_stats.hpp"

using namespace rtigen::sim;
using json = nlohmann::ordered_json;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "bench_vehicle.json";
  const Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml");
  const Setup st = check_scenario(sc, builtin_registry());
  const int phases[4] = {kCtrlPrepare, kCtrlFeedback, kEstPrepare, kEstFeedback};
  const char* names[4] = {"nmpc_prepare", "nmpc_feedback", "mhe_prepare", "mhe_feedback"};
  const double paper[4] = {5.8, 15.2, 5.0, 16.6};
  json j;
  j["scenario"] = sc.name;
  j["paper_ms"] = {{"nmpc_prepare", 5.8}, {"nmpc_feedback", 15.2}, {"mhe_prepare", 5.0},
                   {"mhe_feedback", 16.6}, {"nmpc_prepare_speedup_2_threads", 1.43},
                   {"mhe_prepare_speedup_2_threads", 1.43}, {"cpu", "2.8 GHz Intel i7 mobile"}};
  double med[2][4] = {};
  bool ok = true;
  for (int threads = 1; threads <= 2; ++threads) {
    const RunLog log = run_closed_loop(sc, st, run_options(sc, 1, threads));
    const Evaluation ev = evaluate(sc, st, run_options(sc, 1, threads), log);
    ok = ok && ev.success;
    json r;
    r["threads"] = threads;
    r["success"] = ev.success;
    for (int q = 0; q < 4; ++q) {
      const TimingStats t = timing_stats(log.ns[phases[q]]);
      r[std::string(names[q]) + "_us"] = {{"median", t.median_us}, {"p99", t.p99_us}, {"max", t.max_us}};
      med[threads - 1][q] = t.median_us;
    }
    j["runs"].push_back(r);
  }
  j["nmpc_prepare_speedup_2_threads"] = med[1][0] > 0 ? med[0][0] / med[1][0] : 0.0;
  j["mhe_prepare_speedup_2_threads"] = med[1][2] > 0 ? med[0][2] / med[1][2] : 0.0;
  {
    std::ifstream la("/proc/loadavg");
    std::string l;
    if (la && std::getline(la, l)) j["loadavg"] = l;
  }
  std::ofstream(out) << j.dump(2) << "\n";

  std::printf("Table 3 (paper's scenario, %s; ms; median / p99 / max over the run)\n", sc.name.c_str());
  std::printf("  %-14s %-26s %-26s %s\n", "", "1 thread", "2 threads", "paper");
  for (int q = 0; q < 4; ++q) {
    const auto& a = j["runs"][0][std::string(names[q]) + "_us"];
    const auto& b = j["runs"][1][std::string(names[q]) + "_us"];
    std::printf("  %-14s %7.3f %7.3f %8.3f   %7.3f %7.3f %8.3f   %5.1f\n", names[q],
                a["median"].get<double>() * 1e-3, a["p99"].get<double>() * 1e-3,
                a["max"].get<double>() * 1e-3, b["median"].get<double>() * 1e-3,
                b["p99"].get<double>() * 1e-3, b["max"].get<double>() * 1e-3, paper[q]);
  }
  std::printf("  preparation speedup at 2 threads (medians): NMPC %.2f (paper 1.43), MHE %.2f (paper 1.43)\n",
              j["nmpc_prepare_speedup_2_threads"].get<double>(), j["mhe_prepare_speedup_2_threads"].get<double>());
  if (j.contains("loadavg")) std::printf("  load average: %s\n", j["loadavg"].get<std::string>().c_str());
  std::printf("  JSON: %s\n", out.c_str());
  return ok ? 0 : 1;
}
