// Shared by the RTI benchmarks (bench_rti, bench_chain): closed-loop timing of one
// solver — preparation and feedback median / p99 / max, QP iterations, memory.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

namespace bench {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median, p99, max;
};
inline Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))]; };
  return {at(0.5), at(0.99), v.back()};
}

// One closed loop of `samples` RTI steps; a row of the report.
template <class Init, class Prep, class Fb, class Shift, class Plant>
nlohmann::json run(const char* name, int N, int nx, int nz, int nc, size_t bytes, std::vector<double> x,
                   int nu, int samples, Init init, Prep prep, Fb fb, Shift shift, Plant plant,
                   const int* qp_iter) {
  init(x);
  std::vector<double> u(nu), tp, tf, iters;
  for (int k = 0; k < samples; ++k) {
    auto t0 = Clock::now();
    prep();
    auto t1 = Clock::now();
    fb(x, u);
    auto t2 = Clock::now();
    plant(x, u);
    shift();
    tp.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    tf.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    iters.push_back(*qp_iter);
  }
  Stats p = stats(tp), f = stats(tf), it = stats(iters);
  return {{"solver", name}, {"N", N}, {"nx", nx}, {"qp_variables", nz}, {"qp_rows", nc},
          {"samples", samples}, {"memory_bytes", bytes},
          {"prepare_us", {{"median", p.median}, {"p99", p.p99}, {"max", p.max}}},
          {"feedback_us", {{"median", f.median}, {"p99", f.p99}, {"max", f.max}}},
          {"step_us_median", p.median + f.median},
          {"qp_iterations", {{"median", it.median}, {"max", it.max}}}};
}

}  // namespace bench
