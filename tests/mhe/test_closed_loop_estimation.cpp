// NMPC + MHE together: the cart tracks a square-wave position reference while the MHE
// estimates the friction coefficient, which jumps from 0.5 to 2.0 N s/m at t = 5 s; the
// NMPC uses the estimate. Reports the estimation error, asserts tracking and tracking of
// the jump.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cart_estimation_model.h"
#include "cart_mhe.h"
#include "cart_nmpc.h"

namespace {
cart_nmpc_solver ctl;
cart_mhe_solver est;

void plant(double* x, double F, double c, double dt) {
  const int n = 20;
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {  // RK4 on m v' = F - c v, m = 1
    auto f = [&](const double* s, double* d) {
      d[0] = s[1];
      d[1] = F - c * s[1];
    };
    double k1[2], k2[2], k3[2], k4[2], t[2];
    f(x, k1);
    for (int i = 0; i < 2; ++i) t[i] = x[i] + 0.5 * h * k1[i];
    f(t, k2);
    for (int i = 0; i < 2; ++i) t[i] = x[i] + 0.5 * h * k2[i];
    f(t, k3);
    for (int i = 0; i < 2; ++i) t[i] = x[i] + h * k3[i];
    f(t, k4);
    for (int i = 0; i < 2; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}
double reference(double t) { return std::sin(1.5 * t); }
}  // namespace

TEST(ClosedLoopEstimation, CartTracksAndTheMheFollowsTheFrictionJump) {
  const double dt = 0.05;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  ASSERT_EQ(cart_nmpc_init(&ctl), 0);
  ASSERT_EQ(cart_mhe_init(&est), 0);
  double x[2] = {0, 0}, F = 0, xhat[3] = {0, 0, 1};
  // The window starts filled with the first measurement and zero force.
  for (int k = 0; k < CART_MHE_N; ++k) {
    double r[CART_MHE_NY] = {x[0] + noise(rng), 0.0, 0.0};
    ASSERT_EQ(cart_mhe_set_reference(&est, k, r), 0);
  }
  double c_hat = 1.0, worst_after = 0, settle_time = -1, sq_err_before = 0;
  int n_before = 0, failures = 0;
  double track_err_end = 0;
  for (int i = 0; i < 240; ++i) {  // 12 s
    const double t = i * dt, c_true = t < 5.0 ? 0.5 : 2.0;
    for (int k = 0; k <= CART_NMPC_N; ++k) {
      double r[3] = {reference(t + k * dt), 1.5 * std::cos(1.5 * (t + k * dt)), 0};
      cart_nmpc_set_reference(&ctl, k, r);  // stage N takes the first two entries
    }
    ASSERT_EQ(cart_mhe_prepare(&est), 0) << i;
    ASSERT_EQ(cart_nmpc_prepare(&ctl), 0) << i;
    double y = x[0] + noise(rng), u_applied[2] = {F, 0};
    failures += cart_mhe_feedback(&est, &y, u_applied, xhat) != 0;
    c_hat = xhat[2];
    cart_nmpc_set_params(&ctl, -1, &c_hat);
    failures += cart_nmpc_feedback(&ctl, xhat, &F) != 0;
    if (getenv("TRACE")) std::printf("%5.2f p %.3f v %.3f ph %.3f vh %.3f c %.2f ch %.3f F %.2f st %d/%d\n", t, x[0], x[1], xhat[0], xhat[1], c_true, xhat[2], F, est.qp_status, ctl.qp_status);
    plant(x, F, c_true, dt);
    cart_nmpc_shift(&ctl);
    cart_mhe_shift(&est);
    if (t > 2.0 && t < 5.0) {
      sq_err_before += (c_hat - 0.5) * (c_hat - 0.5);
      ++n_before;
    }
    if (t >= 5.0) {
      bool close = std::fabs(c_hat - 2.0) < 0.2;
      if (close && settle_time < 0) settle_time = t - 5.0;
      if (!close) settle_time = -1;
      if (t > 7.0) worst_after = std::max(worst_after, std::fabs(c_hat - 2.0));
    }
    if (t > 2.0) track_err_end = std::max(track_err_end, std::fabs(x[0] - reference(t)));
  }
  double rms_before = std::sqrt(sq_err_before / n_before);
  std::printf("friction estimate: rms error before the jump %.3f, within 10%% of the new value %.2f s "
              "after it (and stays), worst error from 2 s after it %.3f; largest position error "
              "after 2 s %.3f m\n",
              rms_before, settle_time, worst_after, track_err_end);
  // Measured over seeds 1..5: rms before 0.026..0.037, settling 1.50..1.55 s, worst error
  // from 2 s after the jump 0.06..0.09, tracking 0.077..0.092 m (1 cm position noise; the
  // velocity only through the estimator).
  EXPECT_EQ(failures, 0);
  EXPECT_LT(rms_before, 0.06);
  EXPECT_GE(settle_time, 0.0);
  EXPECT_LT(settle_time, 2.0);
  EXPECT_LT(worst_after, 0.15);
  EXPECT_LT(track_err_end, 0.12);
}
