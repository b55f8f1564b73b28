// Shared by the RTI benchmarks (bench_rti, bench_chain): closed-loop timing of one
// solver — preparation and feedback median / p99 / p99.9 / max, the distribution of the
// QP iterations (over the run and in the samples after a disturbance), memory.
//
// Options (bench::parse_option): --samples K, --paced (feedback at its tick k * period
// of the wall clock, prepare right after the sample before, as a real-time iteration
// runs them: the solver idles between its calls, so caches cool and OpenMP's threads
// sleep; run with OMP_WAIT_POLICY=active to keep them spinning), --period-us P (the
// pace; default the solver's sample period), --kick-every K (a push to the plant's
// state every K samples, 0: none; default 100), --only NAME (only that solver),
// --max-qp-iterations K (the QP's cap, set after init),
// --warmup K (K prepare + feedback at the initial state before the loop, untimed: the
// first sample's QP then starts warm, as after a real loop's start-up), --realtime
// (realtime_setup.hpp: mlockall, the stack faulted in, one CPU, SCHED_FIFO where
// permitted; what was done is the row's "realtime").
//
// Work per call: under valgrind --tool=callgrind each prepare and feedback is dumped on
// its own (client requests; no-ops otherwise): scripts/perf/work_per_call.py counts the
// instructions of every call, the deterministic part of the tail.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "realtime_setup.hpp"

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define BENCH_WORK_ZERO() CALLGRIND_ZERO_STATS
#define BENCH_WORK_DUMP(what) CALLGRIND_DUMP_STATS_AT(what)
#endif
#endif
#ifndef BENCH_WORK_ZERO
#define BENCH_WORK_ZERO() ((void)0)
#define BENCH_WORK_DUMP(what) ((void)0)
#endif

namespace bench {

using Clock = std::chrono::steady_clock;

struct Options {
  int samples = 0;        // 0: the solver's own count
  bool paced = false;
  double period_us = 0;   // 0: the solver's sample period
  int kick_every = 100;   // 0: no disturbance
  std::string only;       // empty: every solver
  int max_qp_iterations = 0;  // > 0: set_max_qp_iterations after init
  int warmup = 0;         // RTI iterations at the initial state before the loop (untimed)
  std::string realtime;   // --realtime: what realtime_setup did; empty: not asked
};
inline Options& options() {
  static Options o;
  return o;
}
inline bool wanted(const std::string& name) { return options().only.empty() || options().only == name; }

// Reads the option at argv[i] (advancing i past its value); false if it is not one.
inline bool parse_option(int& i, int argc, char** argv) {
  const std::string a = argv[i];
  Options& o = options();
  auto value = [&]() -> const char* {
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", a.c_str());
      std::exit(2);
    }
    return argv[++i];
  };
  if (a == "--paced") o.paced = true;
  else if (a == "--samples") o.samples = std::max(1, std::atoi(value()));
  else if (a == "--period-us") o.period_us = std::atof(value());
  else if (a == "--kick-every") o.kick_every = std::max(0, std::atoi(value()));
  else if (a == "--only") o.only = value();
  else if (a == "--max-qp-iterations") o.max_qp_iterations = std::max(1, std::atoi(value()));
  else if (a == "--warmup") o.warmup = std::max(0, std::atoi(value()));
  else if (a == "--realtime") o.realtime = realtime_setup(true);
  else return false;
  return true;
}

// Nearest rank: the ceil(q n)-th smallest value.
inline double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  size_t r = static_cast<size_t>(q * sorted.size() + 1 - 1e-9);
  return sorted[std::min(sorted.size(), std::max<size_t>(1, r)) - 1];
}
inline nlohmann::json stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const double med = quantile(v, 0.5), p999 = quantile(v, 0.999);
  return {{"median", med}, {"p90", quantile(v, 0.9)}, {"p99", quantile(v, 0.99)}, {"p99.9", p999},
          {"max", v.empty() ? 0.0 : v.back()}, {"p99.9_over_median", med > 0 ? p999 / med : 0.0}};
}
// QP iterations: their order statistics and a histogram by powers of two
// ("0", "1", "2-3", "4-7", ...).
inline nlohmann::json iteration_stats(const std::vector<double>& it) {
  nlohmann::json j = stats(it), h = nlohmann::json::object();
  for (double v : it) {
    int lo = 0, hi = 0;
    while (hi < v) lo = hi + 1, hi = 2 * hi + 1;
    const std::string key = lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
    h[key] = h.value(key, 0) + 1;
  }
  j["histogram"] = h;
  return j;
}
// iteration_stats' histogram as text, in order: " 0:381 1:12 2-3:4"
template <class Json>
std::string histogram_text(const Json& it) {
  std::string out;
  for (int lo = 0, hi = 0; lo <= it["max"].template get<double>(); lo = hi + 1, hi = 2 * hi + 1) {
    const std::string key = lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
    if (it["histogram"].contains(key))
      out += " " + key + ":" + std::to_string(it["histogram"][key].template get<int>());
  }
  return out;
}

// What a loop knows beyond its calls: the sample period (the pace of --paced), the push
// added to the plant's state every options().kick_every samples (empty: none), and
// where prepare counts its QP iterations (warmstart predicted; null: no QP there).
struct Extra {
  double period_s = 0;
  std::vector<double> kick;
  const int* prepare_iterations = nullptr;
};

// One closed loop of `samples` RTI steps; a row of the report.
template <class Init, class Prep, class Fb, class Shift, class Plant>
nlohmann::json run(const char* name, int N, int nx, int nz, int nc, size_t bytes, std::vector<double> x,
                   int nu, int samples, Init init, Prep prep, Fb fb, Shift shift, Plant plant,
                   const int* qp_iter, const Extra& extra = Extra()) {
  const Options& o = options();
  const std::vector<double>& kick = extra.kick;
  if (o.samples > 0) samples = o.samples;
  const double period_us = o.period_us > 0 ? o.period_us : extra.period_s * 1e6;
  init(x);
  std::vector<double> u(nu);
  for (int k = 0; k < o.warmup; ++k) {
    prep();
    fb(x, u);
  }
  std::vector<double> tp, tf, iters, iters_after, prep_iters;
  const int after = 10;  // "after a disturbance": the samples up to 10 after a kick
  int since_kick = after;
  const auto start = Clock::now();
  for (int k = 0; k < samples; ++k) {
    if (o.kick_every > 0 && !kick.empty() && k > 0 && k % o.kick_every == 0) {
      for (size_t i = 0; i < kick.size() && i < x.size(); ++i) x[i] += kick[i];
      since_kick = 0;
    }
    BENCH_WORK_ZERO();
    auto t0 = Clock::now();
    prep();
    auto t1 = Clock::now();
    BENCH_WORK_DUMP("prepare");
    // paced: the measurement arrives at the tick; prepare ran before it (right after the
    // previous sample), and the solver idles in between, as in a real-time iteration
    if (o.paced && period_us > 0)
      std::this_thread::sleep_until(start + std::chrono::microseconds(static_cast<long long>(k * period_us)));
    auto t1b = Clock::now();
    fb(x, u);
    auto t2 = Clock::now();
    BENCH_WORK_DUMP("feedback");
    plant(x, u);
    shift();
    tp.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    tf.push_back(std::chrono::duration<double, std::micro>(t2 - t1b).count());
    iters.push_back(*qp_iter);
    if (extra.prepare_iterations) prep_iters.push_back(*extra.prepare_iterations);
    if (since_kick++ < after) iters_after.push_back(*qp_iter);
  }
  nlohmann::json p = stats(tp), f = stats(tf);
  nlohmann::json row = {{"solver", name}, {"N", N}, {"nx", nx}, {"qp_variables", nz}, {"qp_rows", nc},
          {"samples", samples}, {"memory_bytes", bytes}, {"paced", o.paced},
          {"period_us", o.paced ? period_us : 0.0}, {"prepare_us", p}, {"feedback_us", f},
          {"step_us_median", p["median"].get<double>() + f["median"].get<double>()},
          {"qp_iterations", iteration_stats(iters)},
          {"qp_iterations_after_kick", iteration_stats(iters_after)},
          {"max_qp_iterations", o.max_qp_iterations}, {"warmup", o.warmup},
          {"realtime", o.realtime.empty() ? "off" : o.realtime}, {"final_state", x}};
  if (extra.prepare_iterations) row["prepare_qp_iterations"] = iteration_stats(prep_iters);
  return row;
}

}  // namespace bench
