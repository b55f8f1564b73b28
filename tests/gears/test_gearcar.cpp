// The switched vehicle of gearcar.rti (three gears via select, N = 10): its relaxed OCP,
// solved by the generated RTI to convergence, against every gear sequence with at most
// two shifts (each solved by the same solver with the multipliers fixed by their
// bounds, so with the same discretisation), and its sum-up rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

extern "C" {
#include "gearcar_nmpc.h"
}

namespace {

constexpr int N = GEARCAR_NMPC_N, NU = GEARCAR_NMPC_NU, NG = GEARCAR_NMPC_INTEGER_COUNT;
constexpr int W0 = GEARCAR_NMPC_INTEGER_FIRST;  // the multipliers follow the torque
const double kV0 = 10.0, kVref = 25.0;

struct Plan {
  double J = 0;
  std::vector<double> v, T, w;  // v: N + 1 nodes; T: N; w: N * NG
  bool converged = false;
};

// The model's cost of the plan: sum_k (v_k - 25)^2 + (0.3 T_k)^2 + 5 (v_N - 25)^2.
double objective(const Plan& p) {
  double J = 5 * (p.v[N] - kVref) * (p.v[N] - kVref);
  for (int k = 0; k < N; ++k) J += (p.v[k] - kVref) * (p.v[k] - kVref) + 0.09 * p.T[k] * p.T[k];
  return J;
}

// RTI iterations at the fixed initial state until the plan stops moving. `bounds(k,
// lo, hi)` may narrow stage k's control bounds; `guess` is stage k's starting control.
Plan solve(const std::function<void(int, double*, double*)>& bounds,
           const std::function<void(int, double*)>& guess) {
  static gearcar_nmpc_solver s;
  EXPECT_EQ(gearcar_nmpc_init(&s), GEARCAR_NMPC_SOLVED);
  for (int k = 0; k < N; ++k) {
    double lo[NU], hi[NU], u[NU];
    for (int i = 0; i < NU; ++i) { lo[i] = 0; hi[i] = 1; }
    bounds(k, lo, hi);
    EXPECT_EQ(gearcar_nmpc_set_control_bounds(&s, k, lo, hi), GEARCAR_NMPC_SOLVED);
    guess(k, u);
    EXPECT_EQ(gearcar_nmpc_set_control_guess(&s, k, u), GEARCAR_NMPC_SOLVED);
  }
  double x0[1] = {kV0}, u0[NU];
  std::vector<double> before(N * NU, 0.0);
  Plan p;
  for (int it = 0; it < 300 && !p.converged; ++it) {
    gearcar_nmpc_prepare(&s);
    gearcar_nmpc_feedback(&s, x0, u0);
    double change = 0;
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < NU; ++i) {
        const double u = gearcar_nmpc_get_control(&s, k)[i];
        change = std::max(change, std::abs(u - before[k * NU + i]));
        before[k * NU + i] = u;
      }
    p.converged = it > 2 && change < 1e-9;
  }
  for (int k = 0; k <= N; ++k) p.v.push_back(gearcar_nmpc_get_state(&s, k)[0]);
  for (int k = 0; k < N; ++k) {
    const double* u = gearcar_nmpc_get_control(&s, k);
    p.T.push_back(u[0]);
    for (int i = 0; i < NG; ++i) p.w.push_back(u[W0 + i]);
  }
  p.J = objective(p);
  return p;
}

Plan relaxed() {
  return solve([](int, double*, double*) {},
               [](int, double* u) { u[0] = 0.5; for (int i = 0; i < NG; ++i) u[W0 + i] = 1.0 / NG; });
}

// The OCP with the gear sequence fixed (multipliers bounded to its unit vectors); T
// free in [0, 1] unless `T` is given (then fixed too: a simulation of those controls).
Plan fixed(const std::vector<int>& gears, const std::vector<double>* T = nullptr) {
  auto unit = [&](int k, double* u) {
    for (int i = 0; i < NG; ++i) u[W0 + i] = i == gears[k];
  };
  return solve(
      [&](int k, double* lo, double* hi) {
        unit(k, lo);
        unit(k, hi);
        if (T) lo[0] = hi[0] = (*T)[k];
      },
      [&](int k, double* u) { u[0] = T ? (*T)[k] : 0.5; unit(k, u); });
}

TEST(Gearcar, TheRelaxedOptimumIsALowerBoundOfEveryGearSequence) {
  const Plan r = relaxed();
  ASSERT_TRUE(r.converged);
  // (a) the multipliers: in [0, 1], summing to 1 on every stage
  for (int k = 0; k < N; ++k) {
    double sum = 0;
    for (int i = 0; i < NG; ++i) {
      EXPECT_GE(r.w[k * NG + i], -1e-9) << k;
      EXPECT_LE(r.w[k * NG + i], 1 + 1e-9) << k;
      sum += r.w[k * NG + i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << "stage " << k;
  }
  // (b) every sequence with at most two shifts: 3 + 54 + 432 OCPs
  double best = 1e300;
  std::vector<int> best_seq;
  int count = 0;
  int total = 1;
  for (int k = 0; k < N; ++k) total *= NG;
  for (int code = 0; code < total; ++code) {  // every sequence, in base NG
    std::vector<int> g(N);
    int shifts = 0;
    for (int k = 0, c = code; k < N; ++k, c /= NG) {
      g[k] = c % NG;
      shifts += k > 0 && g[k] != g[k - 1];
    }
    if (shifts > 2) continue;
    const Plan f = fixed(g);
    ++count;
    EXPECT_TRUE(f.converged);
    if (f.J < best) { best = f.J; best_seq = g; }
  }
  EXPECT_EQ(count, 3 + 3 * 2 * 9 + 3 * 2 * 2 * 36);
  std::printf("relaxed J %.6f, best of %d sequences J %.6f (gears", r.J, count, best);
  for (int g : best_seq) std::printf(" %d", g + 1);
  std::printf(")\n");
  EXPECT_LE(r.J, best + 1e-6);
}

}  // namespace
