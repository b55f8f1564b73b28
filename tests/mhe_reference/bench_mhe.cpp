// MHE timings (reports, asserts no times): preparation and feedback of the generated
// MHEs of this folder over closed-loop runs, one real-time iteration per sample:
//   pend_mhe   (pend_damp.rti: nx 3, nu 1, N 20, gl1 2 steps 4 Newton; QP 23 variables)
//   fric_huber (friction.rti: nx 3, nu 2 + 2 split, N 10, gl1 1 step; QP 43 variables)
//   fric_l2    (friction.rti: nx 3, nu 2, N 10; QP 23 variables)
// Median, p99 and max per phase, printed as a table and written to bench_mhe.json next
// to the test binary, with the machine's load average.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "friction_adapters.hpp"
#include "friction_loop.hpp"
#include "pend_mhe.h"

namespace {

struct Stats {
  double median_us, p99_us, max_us;
};

Stats stats(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  auto q = [&](double p) {
    return 1e6 * t[std::min(t.size() - 1, static_cast<size_t>(std::ceil(p * t.size()) - 1))];
  };
  return {q(0.5), q(0.99), 1e6 * t.back()};
}

// The pendulum with unknown damping, closed loop: plant by RK4, angle noise 0.02,
// random disturbance torque 0.2 (std) per sample.
void run_pendulum(int samples, std::vector<double>& tp, std::vector<double>& tf, int& fails) {
  using clk = std::chrono::steady_clock;
  const int N = PEND_MHE_N, NX = PEND_MHE_NX;
  const double dt = 0.1;
  auto s = std::make_unique<pend_mhe_solver>();
  pend_mhe_init(s.get());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  double x[3] = {1.0, 0.0, 0.4};
  std::vector<double> y;
  const double w0[1] = {0.0};
  for (int t = 0; t < samples; ++t) {
    y.push_back(x[0] + 0.02 * n01(rng));
    if (t < N) {
      double ref[PEND_MHE_NY] = {y[t], 0.0}, g[3] = {y[t], 0.0, 0.2};
      pend_mhe_set_reference(s.get(), t, ref);
      pend_mhe_set_state_guess(s.get(), t, g);
      if (t == N - 1) pend_mhe_set_state_guess(s.get(), N, g);
    } else {
      double est[3];
      auto a = clk::now();
      if (pend_mhe_prepare(s.get()) != 0) ++fails;
      auto b = clk::now();
      if (pend_mhe_feedback(s.get(), &y[t], w0, est) != 0) ++fails;
      auto c = clk::now();
      pend_mhe_shift(s.get());
      tp.push_back(std::chrono::duration<double>(b - a).count());
      tf.push_back(std::chrono::duration<double>(c - b).count());
    }
    const double w = 0.2 * n01(rng);
    const int sub = 20;
    const double h = dt / sub;
    auto f = [&](const double* z, double* d) {
      d[0] = z[1];
      d[1] = -9.81 * std::sin(z[0]) - z[2] * z[1] + w;
      d[2] = 0;
    };
    for (int k = 0; k < sub; ++k) {
      double k1[3], k2[3], k3[3], k4[3], z[3];
      f(x, k1);
      for (int i = 0; i < NX; ++i) z[i] = x[i] + 0.5 * h * k1[i];
      f(z, k2);
      for (int i = 0; i < NX; ++i) z[i] = x[i] + 0.5 * h * k2[i];
      f(z, k3);
      for (int i = 0; i < NX; ++i) z[i] = x[i] + h * k3[i];
      f(z, k4);
      for (int i = 0; i < NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
}

}  // namespace

TEST(BenchMhe, PreparationAndFeedbackTimes) {
  const int samples = 3000, warmup = 20;
  struct Row {
    std::string name;
    int nzq;
    std::vector<double> tp, tf;
    int fails = 0;
  };
  std::vector<Row> rows;
  {
    Row r{"pend_mhe", PEND_MHE_NZQ, {}, {}};
    run_pendulum(samples, r.tp, r.tf, r.fails);
    rows.push_back(std::move(r));
  }
  mheref::FrictionRun cfg;
  cfg.samples = samples;
  cfg.step_at = samples / 2;
  {
    auto h = std::make_unique<mheref::HuberMhe>();
    auto tr = mheref::run_friction(*h, cfg);
    rows.push_back({"fric_huber", FRIC_HUBER_NZQ, tr.t_prep, tr.t_feed, tr.failures});
  }
  {
    auto l = std::make_unique<mheref::L2Mhe>();
    auto tr = mheref::run_friction(*l, cfg);
    rows.push_back({"fric_l2", FRIC_L2_NZQ, tr.t_prep, tr.t_feed, tr.failures});
  }
  double load[3] = {0, 0, 0};
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  std::printf("%-11s %5s %7s | %12s %10s %10s | %12s %10s %10s\n", "solver", "QP n", "samples",
              "prep med us", "p99 us", "max us", "fb med us", "p99 us", "max us");
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Row& r : rows) {
    r.tp.erase(r.tp.begin(), r.tp.begin() + warmup);
    r.tf.erase(r.tf.begin(), r.tf.begin() + warmup);
    const Stats p = stats(r.tp), f = stats(r.tf);
    std::printf("%-11s %5d %7zu | %12.2f %10.2f %10.2f | %12.2f %10.2f %10.2f%s\n",
                r.name.c_str(), r.nzq, r.tp.size(), p.median_us, p.p99_us, p.max_us,
                f.median_us, f.p99_us, f.max_us, r.fails ? "  (solver failures!)" : "");
    out.push_back({{"solver", r.name}, {"qp_variables", r.nzq}, {"samples", r.tp.size()},
                   {"failed_calls", r.fails},
                   {"prepare_us", {{"median", p.median_us}, {"p99", p.p99_us}, {"max", p.max_us}}},
                   {"feedback_us", {{"median", f.median_us}, {"p99", f.p99_us}, {"max", f.max_us}}}});
  }
  std::printf("load average during the run: %.2f (1 min)\n", load[0]);
  nlohmann::ordered_json doc{{"benchmark", "generated MHE, closed loop, one RTI per sample"},
                             {"warmup_samples_dropped", warmup},
                             {"load_average_1min", load[0]},
                             {"solvers", out}};
  const std::string path = std::string(MHEREF_OUT_DIR) + "/bench_mhe.json";
  std::ofstream(path) << doc.dump(2) << "\n";
  std::printf("written %s\n", path.c_str());
}
