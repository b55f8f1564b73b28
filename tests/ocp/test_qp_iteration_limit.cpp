// The QP's iteration limit (`qp max_iterations` in the file, set_max_qp_iterations at
// run time) on the pendulum's swing-up, whose QPs switch many bounds at once: a limit
// at the largest count the run needs changes nothing, a small one is honoured on every
// sample, says so in the status, and still writes controls within their bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pendulum_model.h"
#include "pendulum_swingup.h"
#include "plant.hpp"

namespace {

pendulum_swingup_solver s;

struct Loop {
  std::vector<double> u;
  std::vector<int> status, qp_status, iterations;
  double final_theta = 0;
};

// 100 samples of the swing-up from hanging down; limit 0: the file's
Loop swing_up(int limit) {
  Loop r;
  EXPECT_EQ(pendulum_swingup_init(&s), PENDULUM_SWINGUP_SOLVED);
  if (limit > 0) EXPECT_EQ(pendulum_swingup_set_max_qp_iterations(&s, limit), PENDULUM_SWINGUP_SOLVED);
  std::vector<double> x = {0, M_PI, 0, 0}, u(1);
  pendulum_swingup_set_state_guess(&s, -1, x.data());
  for (int k = 0; k < 100; ++k) {
    pendulum_swingup_prepare(&s);
    r.status.push_back(pendulum_swingup_feedback(&s, x.data(), u.data()));
    r.qp_status.push_back(s.qp_status);
    r.iterations.push_back(s.qp_iterations);
    r.u.push_back(u[0]);
    rk4_plant([](const double* a, const double* b, double* f) { pendulum_f(a, b, nullptr, f); }, x, u,
              2.0 / PENDULUM_SWINGUP_N, 20);
    pendulum_swingup_shift(&s);
  }
  r.final_theta = std::remainder(x[1], 2 * M_PI);
  return r;
}

}  // namespace

TEST(QpIterationLimit, TheDefaultIsTheQpsOwnCapAndALimitAtTheLargestCountChangesNothing) {
  EXPECT_EQ(PENDULUM_SWINGUP_QP_MAX_ITERATIONS, 10000);  // models/pendulum.rti has no `qp`
  const Loop ref = swing_up(0);
  int most = 0;
  for (size_t k = 0; k < ref.status.size(); ++k) {
    EXPECT_EQ(ref.status[k], PENDULUM_SWINGUP_SOLVED) << "sample " << k;
    most = std::max(most, ref.iterations[k]);
  }
  ASSERT_GE(most, 6) << "the swing-up should need several active-set changes in one QP";
  const Loop same = swing_up(most);
  EXPECT_EQ(same.u, ref.u);  // bitwise
  EXPECT_EQ(same.status, ref.status);
  EXPECT_EQ(same.iterations, ref.iterations);
  // one fewer is hit at the samples that needed the most
  const Loop less = swing_up(most - 1);
  int hit = 0;
  for (size_t k = 0; k < less.status.size(); ++k) hit += less.qp_status[k] == PENDULUM_SWINGUP_QP_MAX_ITER;
  EXPECT_GE(hit, 1);
}

TEST(QpIterationLimit, ASmallLimitIsHonouredReportedAndKeepsTheControlsInBounds) {
  const int limit = 2;
  const Loop r = swing_up(limit);
  int limited = 0, failed = 0;
  for (size_t k = 0; k < r.status.size(); ++k) {
    EXPECT_LE(r.iterations[k], limit) << "sample " << k;
    EXPECT_TRUE(std::isfinite(r.u[k]));
    EXPECT_LE(std::fabs(r.u[k]), 40.0 * (1 + 1e-6)) << "sample " << k;  // bound F in [-40, 40]
    if (r.qp_status[k] == PENDULUM_SWINGUP_QP_MAX_ITER) {
      // the last iterate is the step only if it passes the output contract
      EXPECT_TRUE(r.status[k] == PENDULUM_SWINGUP_QP_ITERATION_LIMIT || r.status[k] == PENDULUM_SWINGUP_QP_FAILED)
          << "sample " << k << ": " << pendulum_swingup_status_string(r.status[k]);
    } else {
      EXPECT_NE(r.status[k], PENDULUM_SWINGUP_QP_ITERATION_LIMIT) << "sample " << k;
    }
    limited += r.status[k] == PENDULUM_SWINGUP_QP_ITERATION_LIMIT;
    failed += r.status[k] == PENDULUM_SWINGUP_QP_FAILED;
  }
  EXPECT_GE(limited, 1);
  std::printf("limit %d: %d samples at the limit, %d QP_FAILED of %zu; final theta %.3f\n", limit, limited,
              failed, r.status.size(), r.final_theta);
}

TEST(QpIterationLimit, ALimitBelowOneIsRefused) {
  ASSERT_EQ(pendulum_swingup_init(&s), PENDULUM_SWINGUP_SOLVED);
  ASSERT_EQ(pendulum_swingup_set_max_qp_iterations(&s, 3), PENDULUM_SWINGUP_SOLVED);
  EXPECT_EQ(pendulum_swingup_set_max_qp_iterations(&s, 0), PENDULUM_SWINGUP_BAD_ARGUMENT);
  EXPECT_EQ(pendulum_swingup_set_max_qp_iterations(&s, -5), PENDULUM_SWINGUP_BAD_ARGUMENT);
  EXPECT_EQ(s.qp.settings.max_iter, 3);  // unchanged
}
