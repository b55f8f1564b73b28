// The stage's Gauss-Newton blocks are Q = Jx' W Jx, S = Jx' W Ju, R = Ju' W Ju for any
// weight set with set_weight: a diagonal W takes the path that scales the Jacobians'
// rows, a full one the products (rti_gauss_newton_blocks). Both are checked against
// the products in Eigen, on the Jacobians the solver itself evaluated.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "pendulum_swingup.h"

namespace {
pendulum_swingup_solver s;
constexpr int NX = PENDULUM_SWINGUP_NX, NU = PENDULUM_SWINGUP_NU, NY = PENDULUM_SWINGUP_NY;
using Mat = Eigen::MatrixXd;

// The largest difference of stage 0's Q, S, R from the products, relative to their size.
double blocks_error(const Mat& W) {
  EXPECT_EQ(pendulum_swingup_init(&s), 0);
  const double x0[NX] = {0.1, 2.5, -0.3, 0.7};
  EXPECT_EQ(pendulum_swingup_set_state_guess(&s, -1, x0), 0);
  EXPECT_EQ(pendulum_swingup_set_weight(&s, -1, W.data()), 0);
  EXPECT_EQ(pendulum_swingup_prepare(&s), 0);
  const Mat Jx = Eigen::Map<const Mat>(s.Jx, NY, NX), Ju = Eigen::Map<const Mat>(s.Ju, NY, NU);
  const Mat Q = Eigen::Map<const Mat>(s.Q, NX, NX), S = Eigen::Map<const Mat>(s.S, NX, NU),
            R = Eigen::Map<const Mat>(s.R, NU, NU);
  const Mat Qr = Jx.transpose() * W * Jx, Sr = Jx.transpose() * W * Ju, Rr = Ju.transpose() * W * Ju;
  const double scale = std::max({Qr.norm(), Sr.norm(), Rr.norm()});
  return std::max({(Q - Qr).norm(), (S - Sr).norm(), (R - Rr).norm()}) / scale;
}
}  // namespace

TEST(GaussNewtonBlocks, DiagonalWeight) {
  Mat W = Mat::Zero(NY, NY);
  for (int i = 0; i < NY; ++i) W(i, i) = 0.5 + i;
  EXPECT_LE(blocks_error(W), 1e-15);
  EXPECT_EQ(s.w_diag, 1);
}

TEST(GaussNewtonBlocks, FullWeight) {
  Mat M(NY, NY);
  for (int i = 0; i < NY; ++i)
    for (int j = 0; j < NY; ++j) M(i, j) = std::sin(1.0 + 3 * i + j);
  const Mat W = M * M.transpose() + Mat::Identity(NY, NY);  // symmetric positive definite
  EXPECT_LE(blocks_error(W), 1e-14);
  EXPECT_EQ(s.w_diag, 0);
}
