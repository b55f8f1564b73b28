// Benchmark (reports, asserts nothing): preparation and feedback times of the generated
// RTI solvers in closed loop — median, p99, max — with QP iterations and solver memory.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "crane_model.h"
#include "crane_nmpc.h"
#include "crane_nmpc50.h"
#include "pendulum_model.h"
#include "pendulum_swingup.h"
#include "plant.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median, p99, max;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))]; };
  return {at(0.5), at(0.99), v.back()};
}

pendulum_swingup_solver pend;
crane_nmpc_solver crane10;
crane_nmpc50_solver crane50;

template <class Init, class Prep, class Fb, class Shift, class Plant>
nlohmann::json run(const char* name, int N, size_t bytes, std::vector<double> x, int nu, int samples,
                   Init init, Prep prep, Fb fb, Shift shift, Plant plant, const int* qp_iter) {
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
  std::printf("%-18s N=%-3d prepare %8.1f %8.1f %8.1f | feedback %7.1f %7.1f %7.1f | QP it %4.0f %4.0f | %8zu B\n",
              name, N, p.median, p.p99, p.max, f.median, f.p99, f.max, it.median, it.max, bytes);
  return {{"solver", name}, {"N", N}, {"samples", samples}, {"memory_bytes", bytes},
          {"prepare_us", {{"median", p.median}, {"p99", p.p99}, {"max", p.max}}},
          {"feedback_us", {{"median", f.median}, {"p99", f.p99}, {"max", f.max}}},
          {"step_us_median", p.median + f.median},
          {"qp_iterations", {{"median", it.median}, {"max", it.max}}}};
}

}  // namespace

int main(int argc, char** argv) {
  nlohmann::json out = nlohmann::json::array();
  std::printf("%-18s %-5s %-32s | %-30s | %-12s | memory\n", "solver", "N", "prepare us (median p99 max)",
              "feedback us (median p99 max)", "QP iter");
  auto pend_plant = [](std::vector<double>& x, const std::vector<double>& u) {
    rk4_plant([](const double* a, const double* b, double* f) { pendulum_f(a, b, nullptr, f); }, x, u,
              2.0 / PENDULUM_SWINGUP_N, 20);
  };
  out.push_back(run(
      "pendulum_swingup", PENDULUM_SWINGUP_N, sizeof pend, {0, M_PI, 0, 0}, 1, 400,
      [](std::vector<double>& x) { pendulum_swingup_init(&pend); pendulum_swingup_set_state_guess(&pend, -1, x.data()); },
      [] { pendulum_swingup_prepare(&pend); },
      [](std::vector<double>& x, std::vector<double>& u) { pendulum_swingup_feedback(&pend, x.data(), u.data()); },
      [] { pendulum_swingup_shift(&pend); }, pend_plant, &pend.qp_iterations));
  auto crane_plant = [](double dt) {
    return [dt](std::vector<double>& x, const std::vector<double>& u) {
      rk4_plant([](const double* a, const double* b, double* f) { crane_f(a, b, nullptr, f); }, x, u, dt, 50);
    };
  };
  out.push_back(run(
      "crane_nmpc", CRANE_NMPC_N, sizeof crane10, {0, 0, 0.8, 0, 0, 0}, 2, 400,
      [](std::vector<double>& x) { crane_nmpc_init(&crane10); crane_nmpc_set_state_guess(&crane10, -1, x.data()); },
      [] { crane_nmpc_prepare(&crane10); },
      [](std::vector<double>& x, std::vector<double>& u) { crane_nmpc_feedback(&crane10, x.data(), u.data()); },
      [] { crane_nmpc_shift(&crane10); }, crane_plant(0.1), &crane10.qp_iterations));
  out.push_back(run(
      "crane_nmpc50", CRANE_NMPC50_N, sizeof crane50, {0, 0, 0.8, 0, 0, 0}, 2, 400,
      [](std::vector<double>& x) { crane_nmpc50_init(&crane50); crane_nmpc50_set_state_guess(&crane50, -1, x.data()); },
      [] { crane_nmpc50_prepare(&crane50); },
      [](std::vector<double>& x, std::vector<double>& u) { crane_nmpc50_feedback(&crane50, x.data(), u.data()); },
      [] { crane_nmpc50_shift(&crane50); }, crane_plant(0.05), &crane50.qp_iterations));
  if (argc > 1) std::ofstream(argv[1]) << out.dump(2) << "\n";
  return 0;
}
