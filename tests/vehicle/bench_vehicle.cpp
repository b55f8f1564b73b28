// Table 3 of the paper on our solvers: the paper's scenario (scenarios/icy_obstacles.toml)
// run in closed loop at 1, 2, ... solver threads (up to the cores), the runs interleaved
// and repeated; per thread count the NMPC's and the MHE's prepare / feedback times
// (median, p99, max over every sample of every repetition), the preparation speedup
// over 1 thread, and the paper's figures beside them (VEHICLE.md's reading
// of its garbled Table 3: NMPC prepare 5.8 ms, feedback 15.2 ms; MHE prepare 5.0 ms,
// feedback 16.6 ms; 2-thread speedup 1.43 both, on a 2.8 GHz Intel i7 mobile CPU).
// Before and after each repetition it probes the machine (machine_probe.hpp): a speedup
// read without the state of this shared VM at that moment says little. The speedup is
// printed over every repetition and over those the probes found two cores for (of full
// speed, and of those the ones near each other).
// Writes the JSON to argv[1] (default bench_vehicle.json) and prints the table;
// argv[2], if given, is the number of repetitions (default 9). Options: --paced (each
// sample at its tick of the wall clock, rtigen-sim's --paced: the solvers idle between
// samples; run with OMP_WAIT_POLICY=active), --samples K (the first K of the scenario),
// --realtime (realtime_setup.hpp: mlockall and the stack; neither one CPU nor SCHED_FIFO,
// which the runs at 2 threads cannot have).
// Beside the times (median, p99, p99.9, max): the QP iterations per feedback of both
// solvers (percentiles and a histogram) over every repetition at 1 thread, and their
// instructions per call (bench_instructions.hpp: x86 -O2 / -O3, QEMU's Cortex-M7 and
// Cortex-M4F) from --instructions FILE (default bench_instructions.json), copied into
// the JSON's "instructions".
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_common.hpp"
#include "bench_instructions.hpp"
#include "closed_loop.hpp"
#include "machine_probe.hpp"
#include "registry.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"
#include "summary.hpp"
#include "timing_stats.hpp"

using namespace rtigen::sim;
using json = nlohmann::ordered_json;

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  bool paced = false;
  long samples = -1;
  std::string realtime = "off", instructions_file = "bench_instructions.json";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--paced") paced = true;
    else if (a == "--realtime") realtime = bench::realtime_setup(false);  // 1 and 2 threads: no pinning, no FIFO
    else if (a == "--samples" && i + 1 < argc) samples = std::atol(argv[++i]);
    else if (a == "--instructions" && i + 1 < argc) instructions_file = argv[++i];
    else pos.push_back(a);
  }
  const std::string out = pos.size() > 0 ? pos[0] : "bench_vehicle.json";
  const Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml");
  const Setup st = check_scenario(sc, builtin_registry());
  // the paper's four phases, then the shifts it has no figure for (0 here), which run
  // every sample too: the NMPC's plan, the MHE's arrival-cost update
  const int phases[6] = {kCtrlPrepare, kCtrlFeedback, kEstPrepare, kEstFeedback, kCtrlShift, kEstShift};
  const char* names[6] = {"nmpc_prepare", "nmpc_feedback", "mhe_prepare", "mhe_feedback", "nmpc_shift",
                          "mhe_shift"};
  const double paper[6] = {5.8, 15.2, 5.0, 16.6, 0, 0};
  const int max_threads = std::max(2u, std::min(8u, std::thread::hardware_concurrency()));
  const int reps = pos.size() > 1 ? std::max(1, std::atoi(pos[1].c_str())) : 9;
  auto options = [&](int threads) {
    RunOptions o = run_options(sc, 1, threads, samples);
    o.paced = paced;
    return o;
  };
  json j;
  j["scenario"] = sc.name;
  j["realtime"] = realtime;
  j["paper_ms"] = {{"nmpc_prepare", 5.8}, {"nmpc_feedback", 15.2}, {"mhe_prepare", 5.0},
                   {"mhe_feedback", 16.6}, {"nmpc_prepare_speedup_2_threads", 1.43},
                   {"mhe_prepare_speedup_2_threads", 1.43}, {"cpu", "2.8 GHz Intel i7 mobile"}};
  j["repetitions"] = reps;
  // logs[t - 1][rep]: the runs interleaved (1, 2, ... threads, then again), so a slow
  // stretch of this shared VM falls on every thread count alike
  std::vector<std::vector<RunLog>> logs(max_threads);
  std::vector<rtigen::bench::MachineProbe> probes, probes_after;
  bool ok = true;
  // one run at each thread count first, not counted: the very first run pays the first
  // touch of the solvers' memory and cold caches, all of it in the 1-thread run
  for (int threads = 1; threads <= max_threads; ++threads)
    run_closed_loop(sc, st, options(threads));
  for (int rep = 0; rep < reps; ++rep)
    for (int threads = 1; threads <= max_threads; ++threads) {
      if (threads == 1) probes.push_back(rtigen::bench::probe_machine());
      logs[threads - 1].push_back(run_closed_loop(sc, st, options(threads)));
      if (threads == max_threads) probes_after.push_back(rtigen::bench::probe_machine());
      if (rep == 0) {
        const Evaluation ev = evaluate(sc, st, options(threads), logs[threads - 1].back());
        ok = ok && (ev.success || samples > 0);  // a part of the scenario has no success to judge
      }
    }
  // The repetitions the machine gave two cores of their own to: the probes before and
  // after both found that a second thread did not slow the first (the host changes its
  // placement within seconds). Of those, the ones whose loop ran alone within 25 % of
  // its fastest in this benchmark had two full-speed cores ("free"); in the others the
  // host slowed both cores alike (other guests on their hyperthreads), which slows the
  // arithmetic but not the threads' exchanges and so flatters the speedup.
  // Of those, the ones whose probes' round trips were within kNearMaxRoundTripRatio of
  // the fastest in this benchmark had their two full-speed cores near each other: the
  // host also places the two virtual CPUs far apart at times, where the threads'
  // exchanges cost several times as much at the same speed of arithmetic.
  std::vector<bool> two_cores(reps), free_cores(reps), near_cores(reps);
  int n_two_cores = 0, n_free = 0, n_near = 0;
  double fastest = 0, fastest_trip = 0;
  for (int rep = 0; rep < reps; ++rep)
    for (const auto* p : {&probes[rep], &probes_after[rep]}) {
      if (p->alone_us > 0 && (fastest == 0 || p->alone_us < fastest)) fastest = p->alone_us;
      if (p->round_trip_ns > 0 && (fastest_trip == 0 || p->round_trip_ns < fastest_trip))
        fastest_trip = p->round_trip_ns;
    }
  auto near = [&](const rtigen::bench::MachineProbe& p) {
    return p.round_trip_ns > 0 && p.round_trip_ns <= rtigen::bench::kNearMaxRoundTripRatio * fastest_trip;
  };
  for (int rep = 0; rep < reps; ++rep) {
    const rtigen::bench::MachineProbe &a = probes[rep], &b = probes_after[rep];
    two_cores[rep] = a.sharing() > 0 && a.sharing() <= rtigen::bench::kTwoCoresMaxSharing &&
                     b.sharing() > 0 && b.sharing() <= rtigen::bench::kTwoCoresMaxSharing;
    free_cores[rep] = two_cores[rep] && a.alone_us <= 1.25 * fastest && b.alone_us <= 1.25 * fastest;
    near_cores[rep] = free_cores[rep] && near(a) && near(b);
    n_two_cores += two_cores[rep];
    n_free += free_cores[rep];
    n_near += near_cores[rep];
  }
  // The speedup at t threads: the median over samples of t1[i] / tt[i], sample i of the
  // same repetition (the solvers' results are bitwise the same at any thread count, so
  // the two calls did the same work at nearly the same moment), beside the ratio of the
  // medians; over the repetitions `use` marks (default: all of them).
  const std::vector<bool> all_reps(reps, true);
  auto only = [&](int rep) {
    std::vector<bool> m(reps, false);
    m[rep] = true;
    return m;
  };
  auto paired = [&](int phase, int threads, const std::vector<bool>& use) {
    std::vector<double> r;
    for (int rep = 0; rep < reps; ++rep) {
      if (!use[rep]) continue;
      const auto &a = logs[0][rep].ns[phase], &b = logs[threads - 1][rep].ns[phase];
      for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        if (b[i] > 0) r.push_back(double(a[i]) / double(b[i]));
    }
    if (r.empty()) return 0.0;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    return r[r.size() / 2];
  };
  // The same with each sample's fastest repetition at each thread count: every run does
  // the same work sample for sample (bitwise the same results), so the minimum over the
  // repetitions keeps the sample's own time and drops this VM's slow stretches.
  auto paired_min = [&](int phase, int threads) {
    std::vector<double> r;
    const size_t ns = logs[0][0].ns[phase].size();
    for (size_t i = 0; i < ns; ++i) {
      std::int64_t a = -1, b = -1;
      for (int rep = 0; rep < reps; ++rep) {
        const auto &la = logs[0][rep].ns[phase], &lb = logs[threads - 1][rep].ns[phase];
        if (i < la.size() && la[i] > 0 && (a < 0 || la[i] < a)) a = la[i];
        if (i < lb.size() && lb[i] > 0 && (b < 0 || lb[i] < b)) b = lb[i];
      }
      if (a > 0 && b > 0) r.push_back(double(a) / double(b));
    }
    if (r.empty()) return 0.0;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    return r[r.size() / 2];
  };
  std::vector<std::vector<TimingStats>> ts(max_threads);
  for (int threads = 1; threads <= max_threads; ++threads) {
    json r;
    r["threads"] = threads;
    for (int q = 0; q < 6; ++q) {
      std::vector<std::int64_t> all;
      for (const RunLog& l : logs[threads - 1])
        all.insert(all.end(), l.ns[phases[q]].begin(), l.ns[phases[q]].end());
      const TimingStats t = timing_stats(all);
      ts[threads - 1].push_back(t);
      r[std::string(names[q]) + "_us"] = {{"median", t.median_us}, {"p99", t.p99_us}, {"p99.9", t.p999_us},
                                          {"max", t.max_us}};
    }
    if (threads > 1) {
      r["nmpc_prepare_speedup"] = {{"paired_median", paired(kCtrlPrepare, threads, all_reps)},
                                   {"paired_min_over_reps", paired_min(kCtrlPrepare, threads)},
                                   {"ratio_of_medians", ts[0][0].median_us / ts[threads - 1][0].median_us}};
      r["mhe_prepare_speedup"] = {{"paired_median", paired(kEstPrepare, threads, all_reps)},
                                  {"paired_min_over_reps", paired_min(kEstPrepare, threads)},
                                  {"ratio_of_medians", ts[0][2].median_us / ts[threads - 1][2].median_us}};
    }
    j["runs"].push_back(r);
  }
  // what the machine gave two threads before and after each repetition, beside that
  // repetition's 2-thread speedups
  auto probe_json = [](const rtigen::bench::MachineProbe& p) {
    return json{{"round_trip_ns", p.round_trip_ns},
                {"loop_alone_us", p.alone_us},
                {"loop_two_threads_slower_us", p.together_slow_us},
                {"loop_two_threads_faster_us", p.together_fast_us},
                {"sharing", p.sharing()}};
  };
  for (int rep = 0; rep < reps; ++rep)
    j["machine"].push_back({{"repetition", rep},
                            {"before", probe_json(probes[rep])},
                            {"after", probe_json(probes_after[rep])},
                            {"two_cores", bool(two_cores[rep])},
                            {"two_free_cores", bool(free_cores[rep])},
                            {"two_near_free_cores", bool(near_cores[rep])},
                            {"mhe_prepare_1_thread_median_us",
                             timing_stats(logs[0][rep].ns[kEstPrepare]).median_us},
                            {"nmpc_prepare_speedup_2_threads", paired(kCtrlPrepare, 2, only(rep))},
                            {"mhe_prepare_speedup_2_threads", paired(kEstPrepare, 2, only(rep))}});
  // the QP iterations of every feedback at 1 thread (the same at any count)
  {
    std::vector<double> ctrl_it, est_it;
    for (const RunLog& l : logs[0]) {
      for (const SolverCall& c : l.ctrl) ctrl_it.push_back(c.qp_iterations);
      for (const SolverCall& c : l.est) est_it.push_back(c.qp_iterations);
    }
    j["qp_iterations_1_thread"] = {{"nmpc", json::parse(bench::iteration_stats(ctrl_it).dump())},
                                   {"mhe", json::parse(bench::iteration_stats(est_it).dump())}};
  }
  j["paced"] = paced;
  j["success"] = ok;
  j["nmpc_prepare_speedup_2_threads"] = paired(kCtrlPrepare, 2, all_reps);
  j["mhe_prepare_speedup_2_threads"] = paired(kEstPrepare, 2, all_reps);
  j["two_core_repetitions"] = n_two_cores;
  j["two_free_core_repetitions"] = n_free;
  j["two_near_free_core_repetitions"] = n_near;
  if (n_two_cores > 0) {
    j["nmpc_prepare_speedup_2_threads_two_cores"] = paired(kCtrlPrepare, 2, two_cores);
    j["mhe_prepare_speedup_2_threads_two_cores"] = paired(kEstPrepare, 2, two_cores);
  }
  if (n_free > 0) {
    j["nmpc_prepare_speedup_2_threads_two_free_cores"] = paired(kCtrlPrepare, 2, free_cores);
    j["mhe_prepare_speedup_2_threads_two_free_cores"] = paired(kEstPrepare, 2, free_cores);
  }
  if (n_near > 0) {
    j["nmpc_prepare_speedup_2_threads_two_near_free_cores"] = paired(kCtrlPrepare, 2, near_cores);
    j["mhe_prepare_speedup_2_threads_two_near_free_cores"] = paired(kEstPrepare, 2, near_cores);
  }
  {
    std::ifstream la("/proc/loadavg");
    std::string l;
    if (la && std::getline(la, l)) j["loadavg"] = l;
  }
  std::printf("Table 3 (paper's scenario, %s%s; ms; median / p99 / p99.9 / max over %d runs of each)\n",
              sc.name.c_str(), paced ? ", paced" : "", reps);
  std::printf("  %-14s %-35s %-35s %s\n", "", "1 thread", "2 threads", "paper");
  for (int q = 0; q < 6; ++q) {
    const TimingStats &a = ts[0][q], &b = ts[1][q];
    char pp[16] = "    -";
    if (paper[q] > 0) std::snprintf(pp, sizeof pp, "%5.1f", paper[q]);
    std::printf("  %-14s %7.3f %7.3f %8.3f %8.3f   %7.3f %7.3f %8.3f %8.3f   %s\n", names[q],
                a.median_us * 1e-3, a.p99_us * 1e-3, a.p999_us * 1e-3, a.max_us * 1e-3, b.median_us * 1e-3,
                b.p99_us * 1e-3, b.p999_us * 1e-3, b.max_us * 1e-3, pp);
  }
  for (const char* who : {"nmpc", "mhe"}) {
    const json& it = j["qp_iterations_1_thread"][who];
    std::printf("  %s QP iterations per feedback: p50 %.0f p99 %.0f p99.9 %.0f max %.0f, histogram%s\n", who,
                it["median"].get<double>(), it["p99"].get<double>(), it["p99.9"].get<double>(),
                it["max"].get<double>(), bench::histogram_text(it).c_str());
  }
  // the NMPC's and the MHE's generated prefixes (models/vehicle_nmpc.rti, vehicle_estimator.rti)
  j["instructions"] = json::parse(bench::instruction_report(instructions_file, {"vehicle_nmpc", "vehicle_est"}).dump());
  std::printf("  preparation speedup (median of paired per-sample ratios; the same of each sample's\n"
              "  fastest repetition; ratio of medians):\n");
  for (int threads = 2; threads <= max_threads; ++threads)
    std::printf("    %d threads: NMPC %.2f (%.2f; %.2f), MHE %.2f (%.2f; %.2f); paper at 2: 1.43\n",
                threads, paired(kCtrlPrepare, threads, all_reps), paired_min(kCtrlPrepare, threads),
                ts[0][0].median_us / ts[threads - 1][0].median_us, paired(kEstPrepare, threads, all_reps),
                paired_min(kEstPrepare, threads), ts[0][2].median_us / ts[threads - 1][2].median_us);
  // the subsets (see two_cores above): two cores, two full-speed ones, and those near
  // each other
  for (int set = 0; set < 3; ++set) {
    const std::vector<bool>& use = set == 0 ? two_cores : set == 1 ? free_cores : near_cores;
    const int n = set == 0 ? n_two_cores : set == 1 ? n_free : n_near;
    const char* what = set == 0 ? "two cores" : set == 1 ? "two full-speed cores" : "two full-speed cores near each other";
    if (n > 0)
      std::printf("    2 threads on %s (%d of %d repetitions): NMPC %.2f, MHE %.2f\n", what, n, reps,
                  paired(kCtrlPrepare, 2, use), paired(kEstPrepare, 2, use));
    else
      std::printf("    2 threads on %s: no repetition of %d had them\n", what, reps);
  }
  std::printf("  per repetition: 2-thread speedup (NMPC, MHE), the MHE's 1-thread prepare median,\n"
              "  and the machine before and after it: a cache line's round trip between two\n"
              "  threads, a fixed loop alone and the slower of two threads running it at once,\n"
              "  their ratio (two cores: <= %.2f), and after it that ratio again (\"far\": a round\n"
              "  trip over %.0fx the fastest, %.0f ns):\n",
              rtigen::bench::kTwoCoresMaxSharing, rtigen::bench::kNearMaxRoundTripRatio, fastest_trip);
  for (int rep = 0; rep < reps; ++rep) {
    const rtigen::bench::MachineProbe &p = probes[rep], &q = probes_after[rep];
    std::printf("    %d: %.2f %.2f | %.3f ms | %4.0f ns | %4.0f us, %4.0f us, %.2f | after %.2f%s\n",
                rep + 1, paired(kCtrlPrepare, 2, only(rep)), paired(kEstPrepare, 2, only(rep)),
                timing_stats(logs[0][rep].ns[kEstPrepare]).median_us * 1e-3, p.round_trip_ns, p.alone_us,
                p.together_slow_us, p.sharing(), q.sharing(),
                near_cores[rep]   ? "  two full-speed cores"
                : free_cores[rep] ? "  two full-speed cores, far"
                : two_cores[rep]  ? "  two cores"
                                  : "");
  }
  if (j.contains("loadavg")) std::printf("  load average: %s\n", j["loadavg"].get<std::string>().c_str());
  std::ofstream(out) << j.dump(2) << "\n";
  std::printf("  JSON: %s\n", out.c_str());
  return ok ? 0 : 1;
}
