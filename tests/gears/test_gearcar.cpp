// The switched vehicle of gearcar.rti (three gears via select, N = 10): its relaxed OCP,
// solved by the generated RTI to convergence, against every gear sequence with at most
// two shifts (each solved by the same solver with the multipliers fixed by their
// bounds, so with the same discretisation), and its sum-up rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

extern "C" {
#include "gearcar_model.h"
#include "gearcar_nmpc.h"
}

namespace {

constexpr int N = GEARCAR_NMPC_N, NU = GEARCAR_NMPC_NU, NG = GEARCAR_NMPC_INTEGER_COUNT;
constexpr int W0 = GEARCAR_NMPC_INTEGER_FIRST;  // the multipliers follow the torque
const double kVref = 25.0;
const double kDt = 5.0 / N;  // the horizon's interval
double kV0 = 10.0;          // the initial speed of the current case
gearcar_nmpc_solver g_solver;  // the last solve's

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
  gearcar_nmpc_solver& s = g_solver;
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

// The OCP with the multipliers fixed by their bounds to w (N * NG); T free in [0, 1]
// unless `T` is given (then fixed too: a simulation of those controls).
Plan fixed_w(const std::vector<double>& w, const std::vector<double>* T = nullptr) {
  auto set = [&](int k, double* u) {
    for (int i = 0; i < NG; ++i) u[W0 + i] = w[k * NG + i];
  };
  return solve(
      [&](int k, double* lo, double* hi) {
        set(k, lo);
        set(k, hi);
        if (T) lo[0] = hi[0] = (*T)[k];
      },
      [&](int k, double* u) { u[0] = T ? (*T)[k] : 0.5; set(k, u); });
}

// ... to the unit vectors of a gear sequence (0-based values).
Plan fixed(const std::vector<int>& gears, const std::vector<double>* T = nullptr) {
  std::vector<double> w(N * NG, 0.0);
  for (int k = 0; k < N; ++k) w[k * NG + gears[k]] = 1;
  return fixed_w(w, T);
}

TEST(Gearcar, TheRelaxedOptimumIsALowerBoundOfEveryGearSequence) {
  for (double v0 : {6.0, 10.0, 16.0}) {
  SCOPED_TRACE(v0);
  kV0 = v0;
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
  std::printf("v0 %g: relaxed J %.6f, best of %d sequences J %.6f (gears", v0, r.J, count, best);
  for (int g : best_seq) std::printf(" %d", g + 1);
  std::printf(")\n");
  EXPECT_LE(r.J, best + 1e-6);
  }
}

// f_i(v, T), its derivative in v
double f(double v, double T, int gear, double* dfdv) {
  gearcar_real x[1] = {v}, u[NU] = {T}, xdot[1], dx[1], du[NU];
  for (int i = 0; i < NG; ++i) u[W0 + i] = i == gear;
  gearcar_f_jac(x, u, nullptr, xdot, dx, du, nullptr);
  *dfdv = dx[0];
  return xdot[0];
}

// (c) The relaxed plan rounded by SUR, simulated with the relaxed torque (the same
// discretisation: the solver with every control fixed by its bounds), stays within the
// bound of Sager, Bock and Diehl (2012, Theorem 5) on the states,
//   |v_round(t) - v_relaxed(t)| <= (M + C t) gap e^(L t),
// with M = max |f_i|, L = max |df_i/dv| and C = L M (d/dt f_i along a solution, T being
// constant on each interval) sampled on the speeds both visit, T in [0, 1], every gear; and so
// its objective is within sum_k w_k (2 |v_k - 25| d_k + d_k^2) of the relaxed one (w_k
// the stage weight, 5 at N). It is also not below the relaxed objective (the rounded
// plan is feasible for the relaxed problem).
TEST(Gearcar, TheRoundedPlanIsWithinTheIntegralityGapBound) {
  // rounds w, simulates both with torque T, checks the state bound; returns the bound
  // on the objective's difference and the rounded simulation
  auto check = [&](const std::vector<double>& w, const std::vector<double>& T, const Plan& ref,
                   Plan* rounded, double* gap_out) {
    std::vector<gearcar_nmpc_real> wr(w.begin(), w.end()), dt(N, kDt);
    std::vector<gearcar_nmpc_int> seq(N);
    gearcar_nmpc_real gap = -1;
    EXPECT_GE(gearcar_nmpc_sur_round(wr.data(), N, NG, dt.data(), 0, -1, 0, seq.data(), &gap), 0);
    *rounded = fixed(std::vector<int>(seq.begin(), seq.end()), &T);
    EXPECT_TRUE(rounded->converged);
    // the constants on the band of speeds both trajectories visit (an interval: the
    // segment between two of their points stays in it, as the theorem's Lipschitz
    // argument needs)
    double lo = 1e300, hi = -1e300, M = 0, L = 0;
    for (int k = 0; k <= N; ++k)
      for (double v : {ref.v[k], rounded->v[k]}) { lo = std::min(lo, v); hi = std::max(hi, v); }
    for (double v = lo; v <= hi + 1e-12; v += (hi - lo) / 400 + 1e-9)
      for (double Tq = 0; Tq <= 1 + 1e-12; Tq += 0.01)
        for (int i = 0; i < NG; ++i) {
          double d;
          M = std::max(M, std::abs(f(v, Tq, i, &d)));
          L = std::max(L, std::abs(d));
        }
    const double C = L * M;
    std::printf("  constants on v in [%.2f, %.2f]: M %.3g, L %.3g, C %.3g\n", lo, hi, M, L, C);
    double dJ = 0;
    for (int k = 0; k <= N; ++k) {
      const double t = k * kDt, d = (M + C * t) * gap * std::exp(L * t);
      EXPECT_LE(std::abs(rounded->v[k] - ref.v[k]), d + 1e-5) << "node " << k;  // (+ solver tolerance)
      dJ += (k == N ? 5 : 1) * (2 * std::abs(ref.v[k] - kVref) * d + d * d);
    }
    *gap_out = gap;
    return dJ;
  };
  int fractional = 0;
  for (double v0 : {6.0, 10.0, 16.0}) {
    SCOPED_TRACE(v0);
    kV0 = v0;
    const Plan r = relaxed();
    ASSERT_TRUE(r.converged);
    for (double x : r.w) fractional += x > 1e-6 && x < 1 - 1e-6;
    // the solver's call on the relaxed plan: the SUR's first value and gap, and the
    // plan's first interval fixed to that value
    std::vector<gearcar_nmpc_real> wr(r.w.begin(), r.w.end()), dt(N, kDt);
    std::vector<gearcar_nmpc_int> seq(N);
    gearcar_nmpc_real gap1 = -1, gap2 = -1;
    ASSERT_GE(gearcar_nmpc_sur_round(wr.data(), N, NG, dt.data(), 0, -1, 0, seq.data(), &gap1), 0);
    gearcar_nmpc_rounding rs;
    gearcar_nmpc_rounding_init(&rs);
    gearcar_nmpc_int value = 0;
    ASSERT_EQ(gearcar_nmpc_round_integer(&g_solver, &rs, &value, &gap2), GEARCAR_NMPC_SOLVED);
    EXPECT_EQ(value, GEARCAR_NMPC_INTEGER_LO + seq[0]);
    EXPECT_NEAR(gap2, gap1, 1e-12);
    for (int i = 0; i < NG; ++i)
      EXPECT_EQ(gearcar_nmpc_get_control(&g_solver, 0)[W0 + i], i == seq[0] ? 1.0 : 0.0);
    Plan q;
    double gap = 0;
    const double dJ = check(r.w, r.T, r, &q, &gap);
    std::printf("v0 %g: gap %.3g, rounded J %.6f, relaxed J %.6f, bound on the difference %.3g\n",
                v0, gap, q.J, r.J, dJ);
    EXPECT_GE(q.J, r.J - 1e-4);
    EXPECT_LE(q.J - r.J, dJ + 1e-4);
  }
  std::printf("fractional multipliers on the relaxed plans: %d of %d\n", fractional, 3 * N * NG);
  // A fractional plan (gear 1 blended into gear 3 over the horizon, T = 0.8): the
  // bound is not vacuous there.
  kV0 = 8.0;
  std::vector<double> w(N * NG, 0.0), T(N, 0.8);
  for (int k = 0; k < N; ++k) {
    const double a = (k + 0.5) / N;
    w[k * NG + 0] = (1 - a) * (1 - a);
    w[k * NG + 2] = a * a;
    w[k * NG + 1] = 1 - w[k * NG] - w[k * NG + 2];
  }
  const Plan b = fixed_w(w, &T);
  ASSERT_TRUE(b.converged);
  Plan q;
  double gap = 0;
  const double dJ = check(w, T, b, &q, &gap);
  double dv = 0;
  for (int k = 0; k <= N; ++k) dv = std::max(dv, std::abs(q.v[k] - b.v[k]));
  std::printf("blended plan: gap %.3g, max |v_round - v_blend| %.3g, J %.4f vs %.4f (bound %.3g)\n",
              gap, dv, q.J, b.J, dJ);
  EXPECT_GT(gap, 0.05);
  EXPECT_LE(std::abs(q.J - b.J), dJ);
}

}  // namespace
