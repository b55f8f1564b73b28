// On a linear system with Gaussian noise, the MHE with the QR arrival-cost update
// reproduces the Kalman filter's estimates: an exact check of the update (the process
// noise row of the update is made negligible, sigma 1e-6, since the window's own noise
// controls carry the process noise here).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "heap_counter.hpp"
#include "lti_mhe.h"

namespace {
lti_mhe_solver s;
}

TEST(MheKalman, ReproducesTheKalmanFilter) {
  const int N = LTI_MHE_N;
  const double sv = 0.1, sw = 0.5;
  ASSERT_EQ(lti_mhe_init(&s), 0);
  // The discretisation the MHE uses (linear: the same at every point).
  ASSERT_EQ(lti_mhe_prepare(&s), 0);
  Eigen::Matrix2d Ad = Eigen::Map<const Eigen::Matrix2d>(s.A);
  Eigen::Vector2d Bd = Eigen::Map<const Eigen::Vector2d>(s.B);
  ASSERT_EQ(lti_mhe_init(&s), 0);

  // Data from that system.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int T = 60;
  std::vector<Eigen::Vector2d> x(T + 1);
  std::vector<double> y(T + 1);
  x[0] = Eigen::Vector2d(n01(rng), n01(rng));
  for (int k = 0; k <= T; ++k) {
    y[k] = x[k](0) + sv * n01(rng);
    if (k < T) x[k + 1] = Ad * x[k] + Bd * (sw * n01(rng));
  }

  // Kalman filter from the same prior as the arrival cost (0, I).
  std::vector<Eigen::Vector2d> kf(T + 1);
  Eigen::Vector2d xp = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  Eigen::RowVector2d C(1, 0);
  for (int k = 0; k <= T; ++k) {
    Eigen::Vector2d K = P * C.transpose() / (C * P * C.transpose() + sv * sv);
    kf[k] = xp + K * (y[k] - C * xp);
    Eigen::Matrix2d Pf = (Eigen::Matrix2d::Identity() - K * C) * P;
    xp = Ad * kf[k];
    P = Ad * Pf * Ad.transpose() + Bd * (sw * sw) * Bd.transpose();
  }

  // MHE: the first window holds y_0 .. y_N, then one new measurement per sample.
  for (int k = 0; k < N; ++k) {
    double ref[2] = {y[k], 0.0};
    ASSERT_EQ(lti_mhe_set_reference(&s, k, ref), 0);
  }
  double worst = 0;
  const double w_applied[1] = {0.0};  // the noise control's "measurement" is its mean
  for (int t = N; t <= T; ++t) {
    double est[2];
    ASSERT_EQ(lti_mhe_prepare(&s), 0);
    ASSERT_EQ(lti_mhe_feedback(&s, &y[t], w_applied, est), 0) << "sample " << t;
    for (int i = 0; i < 2; ++i) {
      double err = std::fabs(est[i] - kf[t](i)) / (1 + std::fabs(kf[t](i)));
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-8) << "sample " << t << " state " << i << ": " << est[i] << " vs " << kf[t](i);
    }
    ASSERT_EQ(lti_mhe_shift(&s), 0);
  }
  std::printf("MHE vs Kalman filter over %d samples: worst relative difference %.2e\n", T - N + 1, worst);
}

TEST(MheKalman, BadMeasurementIsRejectedAndTheEstimatorStaysUsable) {
  ASSERT_EQ(lti_mhe_init(&s), 0);
  ASSERT_EQ(lti_mhe_prepare(&s), 0);
  double bad = std::nan(""), good = 0.3, w[1] = {0}, est[2];
  EXPECT_EQ(lti_mhe_feedback(&s, &bad, w, est), LTI_MHE_NAN_INPUT);
  double winf[1] = {HUGE_VAL};
  EXPECT_EQ(lti_mhe_feedback(&s, &good, winf, est), LTI_MHE_NAN_INPUT);
  EXPECT_EQ(lti_mhe_feedback(&s, &good, w, est), 0);
  EXPECT_TRUE(std::isfinite(est[0]) && std::isfinite(est[1]));
}

TEST(MheKalman, NonDiagonalStageWeightIsRejected) {
  // the arrival update uses the square roots of W's diagonal: a full W would be
  // half ignored there, so set_weight refuses it and keeps the weight it had
  ASSERT_EQ(lti_mhe_init(&s), 0);
  const int ny = LTI_MHE_NY;
  std::vector<double> W(ny * ny, 0.0), before(s.W, s.W + ny * ny);
  for (int i = 0; i < ny; ++i) W[i + ny * i] = 2.0 + i;
  W[1] = W[ny] = 0.5;
  EXPECT_EQ(lti_mhe_set_weight(&s, -1, W.data()), LTI_MHE_BAD_ARGUMENT);
  EXPECT_EQ(std::vector<double>(s.W, s.W + ny * ny), before);
  W[1] = W[ny] = 0.0;
  EXPECT_EQ(lti_mhe_set_weight(&s, -1, W.data()), 0);
  EXPECT_EQ(s.W[ny + 1], 3.0);
  EXPECT_EQ(lti_mhe_prepare(&s), 0);
}

TEST(MheKalman, NoHeapAllocationIn1000Samples) {
  ASSERT_EQ(lti_mhe_init(&s), 0);
  double y = 0.1, w[1] = {0}, est[2];
  rtigen::test::HeapCount heap;
  for (int k = 0; k < 1000; ++k) {
    lti_mhe_prepare(&s);
    lti_mhe_feedback(&s, &y, w, est);
    lti_mhe_shift(&s);
    y = -0.9 * y + 0.01;
  }
  EXPECT_EQ(heap.allocations(), 0);
}
