// rtigen-sim SCENARIO.toml --out DIR [--seed N] [--threads N] [--samples N] [--paced]
//            [--set KEY=VALUE]... [--no-timing] [--progress N] [--plot]
//
// Runs a closed-loop scenario and writes DIR/log.csv, DIR/summary.json and DIR/scenario.toml
// (the scenario as run), in a temporary folder renamed to DIR when complete (run_folder.hpp).
// A run stopped by SIGINT/SIGTERM/SIGHUP writes nothing and exits 128 + the signal.
// Exit status: 0 the run completed and the success criteria hold; 1 it ran but failed
// them (including a run cut short by a non-finite plant state); 2 a bad scenario file or
// bad arguments; 3 the run could not be carried out (a solver's init failed, the output
// could not be written).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <unistd.h>

#include "closed_loop.hpp"
#include "registry.hpp"
#include "run_folder.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"
#include "summary.hpp"
#include "version/version.hpp"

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
  const nlohmann::ordered_json timing = j.value("timing_us", nlohmann::ordered_json::object());
  for (const auto& [phase, t] : timing.items()) {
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
  if (j.contains("faults")) os << "  faults active on " << j["faulted_samples"] << " samples\n";
  if (j.value("propagated_estimates", 0) > 0 || j.value("fallback_controls", 0) > 0)
    os << "  propagated estimates: " << j.value("propagated_estimates", 0)
       << ", fallback controls: " << j.value("fallback_controls", 0) << "\n";
  // The obstacle scenario's figures (issue 6), when present.
  auto num = [](const nlohmann::ordered_json& v, const char* f = "%.3f") {
    char b[32];
    if (v.is_null()) return std::string("-");
    std::snprintf(b, sizeof b, f, v.get<double>());
    return std::string(b);
  };
  if (j.contains("min_clearance_m")) {
    os << "obstacles (collision: " << (j["collision"].get<bool>() ? "YES" : "no") << "):\n";
    for (std::size_t o = 0; o < j["min_clearance_m"].size(); ++o)
      os << "  min clearance to " << j["obstacle_names"][o].get<std::string>() << ": "
         << num(j["min_clearance_m"][o]) << " m\n";
    os << "  max slack (stage 0, constraint violation paid): " << num(j["max_slack_m"], "%.3g") << " m\n";
  }
  if (j.contains("estimation"))
    for (const auto& e : j["estimation"]) {
      os << "estimate of " << e["name"].get<std::string>() << " (tolerance "
         << num(e["tolerance"], "%.3g") << "):\n";
      for (const auto& seg : e["segments"])
        os << "  from " << e["over"].get<std::string>() << " = " << num(seg["from"], "%.0f")
           << " (true " << num(seg["true_value"], "%.2f") << "): RMS error " << num(seg["rms_error"])
           << ", max " << num(seg["max_abs_error"]) << ", within tolerance after "
           << num(seg["settle_distance"], "%.1f") << " (for good after "
           << num(seg["settled_for_good_after"], "%.1f") << "), RMS after that "
           << num(seg["rms_error_after_settling"]) << "\n";
    }
  if (j.contains("rms_estimation_error")) {
    os << "RMS estimation error per group:\n";
    for (const auto& [g, v] : j["rms_estimation_error"].items())
      os << "  " << g << ": " << num(v["rms"], "%.3g") << "\n";
  }
  if (j.contains("timing") && !j["timing"].empty()) {
    os << "Table 3 (ours: median / p99 / max in ms; the paper's value, 2.8 GHz i7 mobile):\n";
    const char* keys[6] = {"nmpc_prepare_us", "nmpc_feedback_us", "mhe_prepare_us",
                           "mhe_feedback_us", "nmpc_shift_us",    "mhe_shift_us"};
    const char* paper[6] = {"nmpc_prepare", "nmpc_feedback", "mhe_prepare",
                            "mhe_feedback", "nmpc_shift",    "mhe_shift"};
    for (int q = 0; q < 6; ++q) {
      if (!j["timing"].contains(keys[q])) continue;
      const auto& t = j["timing"][keys[q]];
      const auto& pm = j["timing_paper_ms"];
      char b[160], pp[32] = "    (not in the paper)";
      if (pm.contains(paper[q])) std::snprintf(pp, sizeof pp, "    paper %5.1f", pm[paper[q]].get<double>());
      std::snprintf(b, sizeof b, "  %-14s %8.3f %8.3f %8.3f%s\n", paper[q], t["median"].get<double>() * 1e-3,
                    t["p99"].get<double>() * 1e-3, t["max"].get<double>() * 1e-3, pp);
      os << b;
    }
  }
  for (const Criterion& c : ev.criteria)
    os << "  [" << (c.ok ? "ok" : "FAIL") << "] " << c.name << ": " << c.detail << "\n";
  os << (ev.success ? "SUCCESS" : "FAILED") << " (" << (out / "summary.json").string() << ")\n";
}

// A paced loop idles between samples, and by default the OpenMP runtime then puts the
// solvers' other threads to sleep (after a few milliseconds of spinning): every prepare
// waits for them to wake, which took milliseconds on this project's virtual machine
// (the paper's scenario paced at 2 threads: MHE prepare median 7.7 ms, against
// 0.32-0.41 ms with the threads spinning and 0.66-0.72 ms on one thread). An ECU gives
// them cores of their own and lets them spin. The runtime reads OMP_WAIT_POLICY when the
// process starts, so rtigen-sim starts itself again with it set to active; a policy the
// user set is kept.
void keep_threads_spinning(char** argv) {
  if (setenv("OMP_WAIT_POLICY", "active", 1) == 0) execv("/proc/self/exe", argv);
  std::cerr << "rtigen-sim: note: could not restart with OMP_WAIT_POLICY=active: the "
               "solvers' threads sleep between paced samples, and every prepare waits for "
               "them to wake\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rtigen-sim: runs a closed-loop NMPC/MHE scenario (TOML) on the true plant"};
  app.set_version_flag("--version", "rtigen-sim " + rtigen::version_string());
  std::string scenario_file, out_dir;
  long long seed = -1;
  int threads = -1;
  long samples = -1;
  bool quiet = false, paced = false, no_timing = false, plot = false;
  std::vector<std::string> sets;
  long progress = 0;
  app.add_option("scenario", scenario_file, "scenario file (.toml)")->required();
  app.add_option("-o,--out", out_dir, "output folder (created if missing)")->required();
  app.add_option("--seed", seed, "noise seed (overrides [scenario] seed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--threads", threads, "solver threads (overrides [scenario] threads)")
      ->check(CLI::Range(1, 256));
  app.add_option("--samples", samples, "number of samples (overrides duration/sample_time)")
      ->check(CLI::Range(1L, 100000000L));
  app.add_flag("--paced", paced,
               "start each sample at its tick of the wall clock (k * sample_time), as an "
               "ECU's loop does: the solvers' threads idle between samples");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.add_option("--set", sets, "KEY=VALUE: override a scenario value (repeatable), e.g. "
                 "noise.dropout=0.1, obstacle[1].width=0.9, param_profile[0].value[1]=0.6")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--no-timing", no_timing,
               "leave every wall-clock figure out of log.csv and summary.json (and the thread "
               "count): the files are a function of scenario, seed and options alone");
  app.add_option("--progress", progress, "a progress line on stderr every N samples "
                 "(default: one line kept up to date when stderr is a terminal)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--plot", plot, "draw the figures into DIR (scripts/plot_scenario.py)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  Scenario sc;
  Setup setup;
  try {
    sc = load_scenario(scenario_file, sets);
    setup = check_scenario(sc, builtin_registry());
  } catch (const ScenarioError& e) {
    std::cerr << "rtigen-sim: error: " << e.what() << "\n";
    return 2;
  }
  RunOptions opt = run_options(sc, seed, threads, samples);
  opt.paced = paced;
  opt.timing = !no_timing;
  opt.progress = progress_reporter(progress, !quiet && isatty(STDERR_FILENO), sc.name);
  catch_stop_signals();
  if (paced && opt.threads > 1 && !std::getenv("OMP_WAIT_POLICY")) keep_threads_spinning(argv);
  try {
    RunFolder folder(out_dir);
    RunLog log = run_closed_loop(sc, setup, opt);
    if (log.stopped) {
      std::cerr << "rtigen-sim: stopped by signal " << stop_signal() << " after " << log.samples
                << " samples: nothing written\n";
      return 128 + stop_signal();
    }
    Evaluation ev = evaluate(sc, setup, opt, log);
    write_csv(log, (folder.path() / "log.csv").string(), opt.timing);
    write_json(ev.summary, (folder.path() / "summary.json").string());
    write_text(sc.as_run, (folder.path() / "scenario.toml").string());
    const int plotted = plot ? plot_run(folder.path()) : 0;
    folder.commit();
    if (!quiet) print_summary(ev, out_dir, std::cout);
    if (plotted != 0) {
      std::cerr << "rtigen-sim: error: --plot: the plotting script failed (status " << plotted << ")\n";
      return 3;
    }
    return ev.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rtigen-sim: error: " << e.what() << "\n";
    return 3;
  }
}
