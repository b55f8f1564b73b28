// rtigen-sim SCENARIO.toml --out DIR [--seed N] [--threads N] [--samples N]
//
// Runs a closed-loop scenario and writes DIR/log.csv and DIR/summary.json.
// Exit status: 0 the run completed and the success criteria hold; 1 it ran but failed
// them (including a run cut short by a non-finite plant state); 2 a bad scenario file or
// bad arguments; 3 the run could not be carried out (a solver's init failed, the output
// could not be written).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "closed_loop.hpp"
#include "registry.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"
#include "summary.hpp"

namespace fs = std::filesystem;
using namespace rtigen::sim;

namespace {

void print_summary(const Evaluation& ev, const fs::path& out, std::ostream& os) {
  const nlohmann::ordered_json& j = ev.summary;
  os << "scenario " << j["scenario"].get<std::string>() << ": " << j["samples"] << " samples, "
     << "controller " << j["controller"].get<std::string>();
  if (!j["estimator"].is_null()) os << ", estimator " << j["estimator"].get<std::string>();
  os << ", seed " << j["seed"] << "\n";
  os << "final state:";
  for (const auto& [k, v] : j["final_state"].items()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, " %s=%.4g", k.c_str(), v.get<double>());
    os << buf;
  }
  os << "\n";
  for (const auto& [phase, t] : j["timing_us"].items()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-20s median %9.1f us  p99 %9.1f us  max %9.1f us\n",
                  phase.c_str(), t["median"].get<double>(), t["p99"].get<double>(),
                  t["max"].get<double>());
    os << buf;
  }
  for (const auto& [who, c] : j["status_counts"].items()) {
    os << "  " << who << " prepare:";
    for (const auto& [s, n] : c["prepare_status"].items()) os << " " << s << "=" << n;
    os << "; feedback:";
    for (const auto& [s, n] : c["status"].items()) os << " " << s << "=" << n;
    os << "\n";
  }
  for (const Criterion& c : ev.criteria)
    os << "  [" << (c.ok ? "ok" : "FAIL") << "] " << c.name << ": " << c.detail << "\n";
  os << (ev.success ? "SUCCESS" : "FAILED") << " (" << (out / "summary.json").string() << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rtigen-sim: runs a closed-loop NMPC/MHE scenario (TOML) on the true plant"};
  std::string scenario_file, out_dir;
  long long seed = -1;
  int threads = -1;
  long samples = -1;
  bool quiet = false;
  app.add_option("scenario", scenario_file, "scenario file (.toml)")->required();
  app.add_option("-o,--out", out_dir, "output folder (created if missing)")->required();
  app.add_option("--seed", seed, "noise seed (overrides [scenario] seed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "solver threads (overrides [scenario] threads)")
      ->check(CLI::Range(1, 256));
  app.add_option("--samples", samples, "number of samples (overrides duration/sample_time)")
      ->check(CLI::Range(1L, 100000000L));
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  Scenario sc;
  Setup setup;
  try {
    sc = load_scenario(scenario_file);
    setup = check_scenario(sc, builtin_registry());
  } catch (const ScenarioError& e) {
    std::cerr << "rtigen-sim: error: " << e.what() << "\n";
    return 2;
  }
  const RunOptions opt = run_options(sc, seed, threads, samples);
  try {
    fs::create_directories(out_dir);
    RunLog log = run_closed_loop(sc, setup, opt);
    Evaluation ev = evaluate(sc, setup, opt, log);
    write_csv(log, (fs::path(out_dir) / "log.csv").string());
    write_json(ev.summary, (fs::path(out_dir) / "summary.json").string());
    if (!quiet) print_summary(ev, out_dir, std::cout);
    return ev.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rtigen-sim: error: " << e.what() << "\n";
    return 3;
  }
}
