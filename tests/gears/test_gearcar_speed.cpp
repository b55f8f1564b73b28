// The engine-speed bound of gearcar_speed.rti as vanishing constraints: (a) the relaxed
// plan, iterated to convergence at a fixed initial speed, gives a gear weight only where
// that gear's engine speed is within its bound (up to the relaxation e / w), and the
// bound matters (the same solver with its rows opened by set_constraint_bounds plans a
// gear past its limit); (b) in a closed loop on the model (RK4 plant, one real-time
// iteration per sample), the gear that round_integer applies is within its bound at
// every sample, and the controller shifts up through the gears.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

extern "C" {
#include "gearcar_engine_model.h"
#include "gearcar_speed.h"
}

namespace {

constexpr int N = GEARCAR_SPEED_N, NU = GEARCAR_SPEED_NU, NH = GEARCAR_SPEED_NH;
constexpr int NG = GEARCAR_SPEED_INTEGER_COUNT, W0 = GEARCAR_SPEED_INTEGER_FIRST;
const double kRatio[NG] = {9.0, 5.0, 3.0}, kR = 0.3, kLo = 120, kHi = 350, kRelax = 1e-4;
const double kDt = 5.0 / N;
static_assert(NH == 2 * NG + 1, "the engine-speed rows and the sum row");
const int kRows[2 * NG] = {GEARCAR_SPEED_H_ENGINE_LO_GEAR1, GEARCAR_SPEED_H_ENGINE_HI_GEAR1,
                           GEARCAR_SPEED_H_ENGINE_LO_GEAR2, GEARCAR_SPEED_H_ENGINE_HI_GEAR2,
                           GEARCAR_SPEED_H_ENGINE_LO_GEAR3, GEARCAR_SPEED_H_ENGINE_HI_GEAR3};

double engine(double v, int gear) { return v * kRatio[gear] / kR; }
bool within(double v, int gear, double tol) {
  return engine(v, gear) >= kLo - tol && engine(v, gear) <= kHi + tol;
}

// the model in gear `gear` at torque T (the plant: the generated right-hand side)
double vdot(double v, double T, int gear) {
  gearcar_engine_real x[1] = {v}, u[NU] = {T}, xdot[1];
  for (int i = 0; i < NG; ++i) u[W0 + i] = i == gear;
  gearcar_engine_f(x, u, nullptr, xdot);
  return xdot[0];
}

double rk4(double v, double T, int gear, double dt) {
  const int steps = 20;
  const double h = dt / steps;
  for (int j = 0; j < steps; ++j) {
    const double k1 = vdot(v, T, gear), k2 = vdot(v + h / 2 * k1, T, gear);
    const double k3 = vdot(v + h / 2 * k2, T, gear), k4 = vdot(v + h * k3, T, gear);
    v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return v;
}

// Full torque, on each interval the gear of largest force among those within the bound
// (the guess crosscheck_gears.py starts from: the relaxed problem has local optima).
void set_guess(gearcar_speed_solver& s, double v0) {
  double v = v0;
  for (int k = 0; k <= N; ++k) {
    ASSERT_EQ(gearcar_speed_set_state_guess(&s, k, &v), GEARCAR_SPEED_SOLVED);
    if (k == N) break;
    int best = NG - 1;
    for (int i = NG - 1; i >= 0; --i)
      if (within(v, i, 0) && (!within(v, best, 0) || vdot(v, 1, i) > vdot(v, 1, best))) best = i;
    double u[NU] = {1.0};
    for (int i = 0; i < NG; ++i) u[W0 + i] = i == best;
    ASSERT_EQ(gearcar_speed_set_control_guess(&s, k, u), GEARCAR_SPEED_SOLVED);
    v = rk4(v, 1.0, best, kDt);
  }
}

// The engine-speed rows on every stage without an upper end: the problem without the
// bound.
void open_rows(gearcar_speed_solver& s) {
  double lo[NH], hi[NH];
  for (int i = 0; i < NH; ++i) lo[i] = hi[i] = 1;  // (the sum row: its own [1, 1])
  for (int row : kRows) { lo[row] = -1e300; hi[row] = 1e300; }
  EXPECT_EQ(gearcar_speed_set_constraint_bounds(&s, -1, lo, hi), GEARCAR_SPEED_SOLVED);
}

// Iterations at the fixed initial speed until the plan stops moving; with `open`,
// without the bound.
bool converge(gearcar_speed_solver& s, double v0, bool open) {
  EXPECT_EQ(gearcar_speed_init(&s), GEARCAR_SPEED_SOLVED);
  set_guess(s, v0);
  if (open) open_rows(s);
  double x0[1] = {v0}, u0[NU];
  std::vector<double> before(N * NU, 0.0);
  for (int it = 0; it < 100; ++it) {
    EXPECT_EQ(gearcar_speed_prepare(&s), GEARCAR_SPEED_SOLVED);
    EXPECT_EQ(gearcar_speed_feedback(&s, x0, u0), GEARCAR_SPEED_SOLVED);
    double change = 0;
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < NU; ++i) {
        const double u = gearcar_speed_get_control(&s, k)[i];
        change = std::max(change, std::abs(u - before[k * NU + i]));
        before[k * NU + i] = u;
      }
    if (it > 2 && change < 1e-9) return true;
  }
  return false;
}

TEST(GearcarSpeed, TheRelaxedPlanUsesAGearOnlyWithinItsEngineSpeedBound) {
  static gearcar_speed_solver s;
  int outside = 0, past_unbounded = 0;
  for (double v0 : {6.0, 9.0, 11.0, 12.0, 14.0}) {
    SCOPED_TRACE(v0);
    ASSERT_TRUE(converge(s, v0, false));
    for (int k = 0; k < N; ++k) {
      const double v = gearcar_speed_get_state(&s, k)[0];
      const double* u = gearcar_speed_get_control(&s, k);
      double sum = 0;
      for (int i = 0; i < NG; ++i) {
        const double w = u[W0 + i];
        sum += w;
        // the rows themselves, and what they mean: a weight above 1e-3 only within the
        // bound, to e / w = 0.1 rad/s
        EXPECT_LE(w * (engine(v, i) - kHi), kRelax + 1e-9) << "stage " << k << " gear " << i + 1;
        EXPECT_LE(w * (kLo - engine(v, i)), kRelax + 1e-9) << "stage " << k << " gear " << i + 1;
        if (w > 1e-3) EXPECT_TRUE(within(v, i, kRelax / 1e-3)) << "stage " << k << " gear " << i + 1
                                                               << " w " << w << " at " << engine(v, i);
        outside += !within(v, i, 1.0);
      }
      EXPECT_NEAR(sum, 1.0, 1e-9);
    }
    // without the bound the plan runs some gear past its limit (gear 1 above 350 rad/s)
    ASSERT_TRUE(converge(s, v0, true));
    for (int k = 0; k < N; ++k) {
      const double v = gearcar_speed_get_state(&s, k)[0];
      for (int i = 0; i < NG; ++i)
        past_unbounded += gearcar_speed_get_control(&s, k)[W0 + i] > 0.5 && engine(v, i) > kHi + 1;
    }
  }
  std::printf("(stage, gear) pairs outside the bound: %d of %d; past it without the bound, in use: %d\n",
              outside, 5 * N * NG, past_unbounded);
  EXPECT_GT(outside, 0);
  EXPECT_GT(past_unbounded, 0);
}

struct Loop {
  std::vector<int> gears;  // applied, 1-based
  double v = 0, margin = 1e300, worst_inside = -1e300, gap_max = 0;
  int shifts = 0;
};

// 40 samples from 6 m/s: feedback, round_integer, the plant (RK4) over one interval in
// the rounded gear, shift, prepare; with `open`, the engine-speed rows opened.
Loop closed_loop(bool open) {
  static gearcar_speed_solver s;
  Loop L;
  EXPECT_EQ(gearcar_speed_init(&s), GEARCAR_SPEED_SOLVED);
  L.v = 6.0;
  set_guess(s, L.v);
  if (open) open_rows(s);
  gearcar_speed_rounding r;
  gearcar_speed_rounding_init(&r);
  EXPECT_EQ(gearcar_speed_prepare(&s), GEARCAR_SPEED_SOLVED);
  for (int n = 0; n < 40; ++n) {
    double x0[1] = {L.v}, u0[NU];
    EXPECT_EQ(gearcar_speed_feedback(&s, x0, u0), GEARCAR_SPEED_SOLVED) << "sample " << n;
    gearcar_speed_int g = 0;
    gearcar_speed_real gap = 0;
    EXPECT_EQ(gearcar_speed_round_integer(&s, &r, &g, &gap), GEARCAR_SPEED_SOLVED);
    const int gi = static_cast<int>(g - GEARCAR_SPEED_INTEGER_LO);
    if (gi < 0 || gi >= NG) { ADD_FAILURE() << "value " << g; return L; }
    L.shifts += !L.gears.empty() && L.gears.back() != gi + 1;
    L.gears.push_back(gi + 1);
    L.gap_max = std::max(L.gap_max, static_cast<double>(gap));
    const double we = engine(L.v, gi);
    L.margin = std::min(L.margin, std::min(kHi - we, we - kLo));
    double vi = L.v;  // between samples (not the grid the rows are on): reported
    for (int j = 1; j <= 10; ++j) {
      vi = rk4(vi, u0[0], gi, kDt / 10);
      L.worst_inside = std::max(L.worst_inside, engine(vi, gi) - kHi);
    }
    L.v = vi;
    EXPECT_EQ(gearcar_speed_shift(&s), GEARCAR_SPEED_SOLVED);
    EXPECT_EQ(gearcar_speed_prepare(&s), GEARCAR_SPEED_SOLVED);
  }
  std::printf("closed loop from 6 m/s%s: gears", open ? " without the bound" : "");
  for (int g : L.gears) std::printf(" %d", g);
  std::printf("\n  final speed %.3f m/s, %d shifts; the applied gear's engine speed at the samples "
              "%.3g rad/s or more inside [120, 350] (between samples up to %.1f rad/s above 350); "
              "largest integrality gap %.3g\n",
              L.v, L.shifts, L.margin, L.worst_inside, L.gap_max);
  return L;
}

// The gear round_integer applies is within its bound at every sample (where the rows
// hold; up to e / w with w >= 1/3 on interval 0 for the value SUR picks there), which
// the same loop without the bound breaks; the controller shifts up through the gears
// and reaches the reference.
TEST(GearcarSpeed, TheRoundedGearKeepsTheBoundOnThePlantInClosedLoop) {
  const Loop L = closed_loop(false);
  ASSERT_EQ(L.gears.size(), 40u);
  EXPECT_GE(L.margin, -NG * kRelax);
  EXPECT_EQ(L.gears.front(), 1);
  EXPECT_EQ(L.gears.back(), 3);
  for (size_t n = 1; n < L.gears.size(); ++n)
    EXPECT_GE(L.gears[n], L.gears[n - 1]) << "an upshift only, sample " << n;
  EXPECT_NEAR(L.v, 25.0, 0.5);
  const Loop U = closed_loop(true);
  EXPECT_LT(U.margin, -1.0);
}

}  // namespace
