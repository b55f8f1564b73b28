// Closed loops with the generated RTI solvers: the task is achieved and the bounds hold.
#include <gtest/gtest.h>

#include <cmath>

#include "crane_model.h"
#include "crane_limited.h"
#include "crane_nmpc.h"
#include "pendulum_model.h"
#include "pendulum_swingup.h"
#include "plant.hpp"

namespace {
pendulum_swingup_solver pend;  // large: static storage, as on an ECU
crane_nmpc_solver crane;
crane_limited_solver crane_lim;
}  // namespace

TEST(ClosedLoop, PendulumSwingUpFromHangingDown) {
  ASSERT_EQ(pendulum_swingup_init(&pend), PENDULUM_SWINGUP_SOLVED);
  std::vector<double> x = {0, M_PI, 0, 0}, u(1);
  ASSERT_EQ(pendulum_swingup_set_state_guess(&pend, -1, x.data()), 0);
  const double dt = 2.0 / PENDULUM_SWINGUP_N;  // one shooting interval per sample
  double max_abs_f = 0, max_abs_p = 0;
  int failures = 0;
  for (int k = 0; k < 200; ++k) {  // 10 s
    ASSERT_EQ(pendulum_swingup_prepare(&pend), PENDULUM_SWINGUP_SOLVED) << "sample " << k;
    int st = pendulum_swingup_feedback(&pend, x.data(), u.data());
    failures += st != PENDULUM_SWINGUP_SOLVED;
    max_abs_f = std::max(max_abs_f, std::fabs(u[0]));
    rk4_plant([](const double* xx, const double* uu, double* f) { pendulum_f(xx, uu, nullptr, f); },
              x, u, dt, 20);
    max_abs_p = std::max(max_abs_p, std::fabs(x[0]));
    pendulum_swingup_shift(&pend);
  }
  std::printf("pendulum: final theta %.2e, p %.2e, max |F| %.3f, max |p| %.3f\n", x[1], x[0],
              max_abs_f, max_abs_p);
  EXPECT_EQ(failures, 0);
  EXPECT_LT(std::fabs(std::remainder(x[1], 2 * M_PI)), 0.02);  // upright
  EXPECT_LT(std::fabs(x[0]), 0.05);
  EXPECT_LT(std::fabs(x[2]) + std::fabs(x[3]), 0.05);
  EXPECT_LE(max_abs_f, 40.0 + 1e-9);  // the hard bound of the ocp block
  EXPECT_LE(max_abs_p, 2.0 + 0.05);   // the soft bound, up to its penalty's give
}

TEST(ClosedLoop, CraneMovesTheLoadToTheTarget) {
  ASSERT_EQ(crane_nmpc_init(&crane), CRANE_NMPC_SOLVED);
  std::vector<double> x = {0, 0, 0.8, 0, 0, 0}, u(2);
  ASSERT_EQ(crane_nmpc_set_state_guess(&crane, -1, x.data()), 0);
  const double dt = 1.0 / CRANE_NMPC_N;
  double max_u = 0;
  for (int k = 0; k < 100; ++k) {  // 10 s
    ASSERT_EQ(crane_nmpc_prepare(&crane), CRANE_NMPC_SOLVED);
    EXPECT_EQ(crane_nmpc_feedback(&crane, x.data(), u.data()), CRANE_NMPC_SOLVED)
        << "sample " << k << " qp status " << crane.qp_status;
    max_u = std::max({max_u, std::fabs(u[0]), std::fabs(u[1])});
    rk4_plant([](const double* xx, const double* uu, double* f) { crane_f(xx, uu, nullptr, f); }, x,
              u, dt, 50);
    crane_nmpc_shift(&crane);
  }
  std::printf("crane: final xC %.4f xL %.4f theta %.2e, max |u| %.3f\n", x[0], x[2], x[4], max_u);
  EXPECT_NEAR(x[0], 0.5, 0.01);
  EXPECT_NEAR(x[2], 0.8, 0.01);
  EXPECT_LT(std::fabs(x[4]), 0.01);
  EXPECT_LE(max_u, 10.0 + 1e-9);
}

TEST(ClosedLoop, CraneLoadNeverOvershootsItsNonlinearLimit) {
  // Unconstrained, the load swings past the target (crane_nmpc: see the first loop);
  // with the nonlinear path constraint xC + xL sin(theta) <= 0.52 it must not.
  auto load_x = [](const std::vector<double>& x) { return x[0] + x[2] * std::sin(x[4]); };
  double free_max = 0, lim_max = 0;
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<double> x = {0, 0, 0.8, 0, 0, 0}, u(2);
    if (variant == 0) {
      ASSERT_EQ(crane_nmpc_init(&crane), 0);
      crane_nmpc_set_state_guess(&crane, -1, x.data());
    } else {
      ASSERT_EQ(crane_limited_init(&crane_lim), 0);
      crane_limited_set_state_guess(&crane_lim, -1, x.data());
    }
    double& peak = variant == 0 ? free_max : lim_max;
    for (int k = 0; k < 100; ++k) {
      if (variant == 0) {
        ASSERT_EQ(crane_nmpc_prepare(&crane), 0);
        crane_nmpc_feedback(&crane, x.data(), u.data());
      } else {
        ASSERT_EQ(crane_limited_prepare(&crane_lim), 0);
        EXPECT_EQ(crane_limited_feedback(&crane_lim, x.data(), u.data()), 0) << k;
      }
      rk4_plant([](const double* xx, const double* uu, double* f) { crane_f(xx, uu, nullptr, f); }, x,
                u, 0.1, 50);
      peak = std::max(peak, load_x(x));
      if (variant == 0) crane_nmpc_shift(&crane); else crane_limited_shift(&crane_lim);
    }
    if (variant == 1) {
      EXPECT_NEAR(x[0], 0.5, 0.02);
    }
  }
  std::printf("crane load peak x: unconstrained %.4f m, with the limit %.4f m (limit 0.52)\n", free_max, lim_max);
  EXPECT_GT(free_max, 0.52);  // the constraint has something to do
  EXPECT_LE(lim_max, 0.52 + 2e-3);  // RTI: satisfied up to the linearisation error
}
