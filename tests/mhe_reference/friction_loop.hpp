// Closed-loop estimation on the friction model of friction.rti (p' = v, v' = F - mu v,
// mu' = u_mu), shared by test_mhe_huber.cpp and bench_mhe.cpp: the plant simulated here
// (RK4, fine steps), the true mu stepping mid-run, seeded measurement and actuator noise,
// one real-time iteration (prepare, feedback, shift) per sample.
#pragma once

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace mheref {

struct FrictionRun {
  int samples = 400;
  int step_at = 200;            // the true mu steps at this sample
  double mu_before = 0.5, mu_after = 1.0;
  double dt = 0.1;              // horizon 10 intervals over 1.0
  double sigma_p = 0.05;        // measure pv sigma [0.05, 0.02]
  double sigma_v = 0.02;
  double sigma_F = 0.05;        // measure F sigma 0.05: actuator noise on the plant
  unsigned seed = 1;
};

struct FrictionTrace {
  std::vector<double> mu_true, mu_est, v_true, v_est;
  std::vector<double> t_prep, t_feed;  // seconds
  std::vector<double> mu_info;         // arrival information on mu, (Pa'Pa)_mu,mu
  int failures = 0;
};

inline double force(double t) { return 1.0 + 0.5 * std::sin(0.7 * t); }

// Solver: an adapter with N, NY, init, set_reference, set_state_guess, prepare,
// feedback, shift, arrival_weight (see the test files).
template <class Solver>
FrictionTrace run_friction(Solver& S, const FrictionRun& cfg) {
  using clk = std::chrono::steady_clock;
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int N = Solver::N;
  FrictionTrace tr;
  std::vector<double> yp, yv, F;
  double p = 0.0, v = cfg.mu_before > 0 ? force(0) / cfg.mu_before : 1.0;
  auto plant = [&](double mu, double f) {  // one sample interval, RK4 with 20 steps
    const int sub = 20;
    const double h = cfg.dt / sub;
    for (int s = 0; s < sub; ++s) {  // p' = v, v' = f - mu v
      const double k1 = f - mu * v, k2 = f - mu * (v + 0.5 * h * k1);
      const double k3 = f - mu * (v + 0.5 * h * k2), k4 = f - mu * (v + h * k3);
      const double l1 = v, l2 = v + 0.5 * h * k1, l3 = v + 0.5 * h * k2, l4 = v + h * k3;
      p += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
      v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  };
  S.init();
  for (int t = 0; t < cfg.samples; ++t) {
    const double mu = t < cfg.step_at ? cfg.mu_before : cfg.mu_after;
    yp.push_back(p + cfg.sigma_p * n01(rng));
    yv.push_back(v + cfg.sigma_v * n01(rng));
    F.push_back(force(t * cfg.dt));
    tr.mu_true.push_back(mu);
    tr.v_true.push_back(v);
    if (t < N) {  // the first window: y_0 .. y_{N-1} and F_0 .. F_{N-1} as references
      S.set_reference(t, yp[t], yv[t], F[t]);
      S.set_state_guess(t, yp[t], yv[t], 0.5);
      if (t == N - 1) S.set_state_guess(N, yp[t] + cfg.dt * yv[t], yv[t], 0.5);
    } else {
      auto t0 = clk::now();
      if (S.prepare() != 0) ++tr.failures;
      auto t1 = clk::now();
      double est[3];
      if (S.feedback(yp[t], yv[t], F[t - 1], est) != 0) ++tr.failures;
      auto t2 = clk::now();
      tr.t_prep.push_back(std::chrono::duration<double>(t1 - t0).count());
      tr.t_feed.push_back(std::chrono::duration<double>(t2 - t1).count());
      tr.v_est.push_back(est[1]);
      tr.mu_est.push_back(est[2]);
      const double* Pa = S.arrival_weight();  // column 2 of Pa: (Pa'Pa)_22, mu's information
      tr.mu_info.push_back(Pa[6] * Pa[6] + Pa[7] * Pa[7] + Pa[8] * Pa[8]);
      S.shift();
    }
    // the plant moves over [t, t+1] with the applied force (actuator noise on top)
    plant(mu, F[t] + cfg.sigma_F * n01(rng));
  }
  return tr;
}

}  // namespace mheref
