// Benchmark (label bench; reports, asserts no times): the multiple-shooting call with
// sensitivities over the N = 20 vehicle horizon (1 m intervals at 10 m/s) for each
// method, 1 and 2 threads interleaved in the same run; median and max per call, the
// speedup, operation counts per interval. Writes bench_integrator.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reference.hpp"
#include "variant.hpp"

namespace {
using Clock = std::chrono::steady_clock;

struct Stats { double min_us, median_us, max_us; };
Stats stats(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return {t.front(), t[t.size() / 2], t.back()};
}

TEST(Bench, VehicleHorizonWithSensitivities) {
  const TestPoint tp = test_point("vehicle");
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  std::printf("\nvehicle N=20, 1 m intervals, sensitivities (model: generated from models/vehicle.rti); "
              "times per call in us, 1T/2T = 1/2 OpenMP threads, interleaved\n");
  std::printf("%-7s %5s %6s | %8s %8s %8s | %8s %8s %8s | %7s %7s %8s | %3s %5s %3s %9s\n", "method",
              "steps", "newton", "1T min", "1T med", "1T max", "2T min", "2T med", "2T max",
              "spd med", "spd min", "spd pair", "LU", "f_jac", "f", "linalg fl");
  // "paper": the paper's one-stage Gauss-Legendre method (order 2; ACADO's INT_IRK_GL2)
  // with 2 steps per interval, as models/vehicle_nmpc.rti and vehicle_estimator.rti use it.
  for (const char* method : {"paper", "gl1", "gl2", "radau3", "rk4"}) {
    const Variant* v = find_variant(std::string("vehms_") + method);
    ASSERT_TRUE(v);
    const int N = v->intervals, nx = v->nx, nu = v->nu, np = v->np;
    std::vector<double> X(N * nx), U(N * nu), P(N * np), Xn(N * nx), A(N * nx * nx),
        B(N * nx * nu), Pd(N * nx * np);
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < nx; ++i) X[k * nx + i] = tp.x[i];
      for (int i = 0; i < nu; ++i) U[k * nu + i] = tp.u[i];
      for (int i = 0; i < np; ++i) P[k * np + i] = tp.p[i];
    }
    Workspace w1(v->ms_bytes), w2(v->ms_bytes);
    v->ms_init(w1.get());
    v->ms_init(w2.get());
    v->ms_set_threads(w1.get(), 1);
    v->ms_set_threads(w2.get(), 2);
    auto call = [&](void* w) {
      const auto t0 = Clock::now();
      const int s = v->integrate_ms(w, X.data(), U.data(), P.data(), Xn.data(), A.data(), B.data(), Pd.data());
      const auto t1 = Clock::now();
      EXPECT_EQ(s, 0);
      return std::chrono::duration<double, std::micro>(t1 - t0).count();
    };
    for (int r = 0; r < 20; ++r) { call(w1.get()); call(w2.get()); }  // warm start, thread pool
    std::vector<double> t1, t2;
    const int reps = 300;
    for (int r = 0; r < reps; ++r) {
      t1.push_back(call(w1.get()));
      t2.push_back(call(w2.get()));
    }
    const Stats s1 = stats(t1), s2 = stats(t2);
    const double speedup = s1.median_us / s2.median_us;
    // The speedup of each 1-thread call over the 2-thread call right after it: the two
    // share the machine's state of the moment (this VM's speed comes and goes in
    // stretches of many calls), so their median ratio is the stable figure.
    std::vector<double> pair(reps);
    for (int r = 0; r < reps; ++r) pair[r] = t1[r] / t2[r];
    const double speedup_paired = stats(pair).median_us;
    std::printf("%-7s %5d %6d | %8.1f %8.1f %8.1f | %8.1f %8.1f %8.1f | %7.2f %7.2f %8.2f | %3ld %5ld %3ld %9ld\n",
                method, v->steps, v->newton, s1.min_us, s1.median_us, s1.max_us, s2.min_us,
                s2.median_us, s2.max_us, speedup, s1.min_us / s2.min_us, speedup_paired, v->lu_per_interval,
                v->f_jac_per_interval, v->f_per_interval, v->linalg_flops);
    out.push_back({{"method", method}, {"steps", v->steps}, {"newton", v->newton},
                   {"intervals", N}, {"interval_length", v->interval}, {"calls", reps},
                   {"threads1_min_us", s1.min_us}, {"threads1_median_us", s1.median_us},
                   {"threads1_max_us", s1.max_us}, {"threads2_min_us", s2.min_us},
                   {"threads2_median_us", s2.median_us}, {"threads2_max_us", s2.max_us},
                   {"speedup_median", speedup}, {"speedup_min", s1.min_us / s2.min_us},
                   {"speedup_paired_median", speedup_paired},
                   {"per_interval", {{"lu_factorizations", v->lu_per_interval},
                                     {"f_jac_calls", v->f_jac_per_interval},
                                     {"f_calls", v->f_per_interval},
                                     {"linalg_flops", v->linalg_flops}}}});
  }
  // The machine's load during the run: on a shared 2-core machine a busy second core
  // makes the 2-thread figures meaningless (the team waits for a descheduled thread).
  double load[3] = {0, 0, 0};
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  std::printf("load average during the run: %.2f (1 min)\n", load[0]);
  nlohmann::ordered_json doc{{"benchmark", "vehicle N=20 multiple shooting with sensitivities"},
                             {"load_average_1min", load[0]},
                             {"methods", out}};
  const std::string path = std::string(RTIGEN_BINARY_DIR) + "/bench_integrator.json";
  std::ofstream(path) << doc.dump(2) << "\n";
  std::printf("written %s\n", path.c_str());
}
}  // namespace
