// The MHE's QP cap at run time (set_max_qp_iterations) on the cart's friction estimator,
// whose first QP changes its active set (the Huber slacks' bounds, the bound on c) some
// twenty times: capped at 1 over the first samples, a solve that hits the cap says so
// (QP_ITERATION_LIMIT with its last iterate when that keeps the QP's rows, else
// QP_FAILED with the fallback estimate: docs/fault_recovery.md), and the estimate stays
// usable (finite, within the hard bound on c, the position near the truth); with the
// cap lifted, SOLVED again within 3 samples and the friction estimate back at the
// uncapped run's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cart_mhe.h"

namespace {

cart_mhe_solver est;

struct Trace {
  std::vector<int> status, qp_status, iterations;
  std::vector<double> p, p_hat, c_hat;
};

// 8 s of the cart pushed by a known force, friction 0.5 -> 2.0 at 4 s, 1 cm position
// noise; the QP capped at `cap` for the samples [from, to) (cap 0: never).
Trace run(int cap, int from, int to) {
  const double dt = 0.05;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  Trace r;
  EXPECT_EQ(cart_mhe_init(&est), 0);
  double x[2] = {0, 0}, xhat[3];
  for (int k = 0; k < CART_MHE_N; ++k) {
    double ref[CART_MHE_NY] = {noise(rng), 0.0, 0.0};
    EXPECT_EQ(cart_mhe_set_reference(&est, k, ref), 0);
  }
  for (int i = 0; i < 160; ++i) {
    const double t = i * dt, c = t < 4.0 ? 0.5 : 2.0, F = 2 * std::sin(2 * t);
    if (cap > 0 && i == from) EXPECT_EQ(cart_mhe_set_max_qp_iterations(&est, cap), 0);
    if (cap > 0 && i == to)
      EXPECT_EQ(cart_mhe_set_max_qp_iterations(&est, CART_MHE_QP_MAX_ITERATIONS), 0);
    EXPECT_EQ(cart_mhe_prepare(&est), 0) << i;
    double y = x[0] + noise(rng), u_applied[2] = {F, 0};
    r.status.push_back(cart_mhe_feedback(&est, &y, u_applied, xhat));
    r.qp_status.push_back(est.qp_status);
    r.iterations.push_back(est.qp_iterations);
    r.p.push_back(x[0]);
    r.p_hat.push_back(xhat[0]);
    r.c_hat.push_back(xhat[2]);
    for (int s = 0; s < 20; ++s) {  // explicit Euler substeps of m v' = F - c v, m = 1
      const double h = dt / 20, v = x[1];
      x[1] += h * (F - c * v);
      x[0] += h * v;
    }
    cart_mhe_shift(&est);
  }
  return r;
}

}  // namespace

TEST(MheQpCap, CappedSolvesSayQpIterationLimitKeepAUsableEstimateAndRecover) {
  const Trace uncapped = run(0, 0, 0);
  int most = 0, at = -1;
  for (std::size_t k = 0; k < uncapped.status.size(); ++k) {
    ASSERT_EQ(uncapped.status[k], CART_MHE_SOLVED) << k;
    if (uncapped.iterations[k] > most) most = uncapped.iterations[k], at = static_cast<int>(k);
  }
  ASSERT_GE(most, 3) << "the first QP should change its active set several times";
  // capped at 1 over the 10 samples from the one that needed the most
  const int from = at, to = at + 10;
  const Trace capped = run(1, from, to);
  int limited = 0, failed = 0;
  for (int k = 0; k < static_cast<int>(capped.status.size()); ++k) {
    const int st = capped.status[k];
    ASSERT_TRUE(std::isfinite(capped.p_hat[k]) && std::isfinite(capped.c_hat[k])) << k;
    EXPECT_GE(capped.c_hat[k], 0.01 - 1e-9) << k;  // bound c in [0.01, 10]
    EXPECT_LE(capped.c_hat[k], 10 + 1e-9) << k;
    EXPECT_LT(std::fabs(capped.p_hat[k] - capped.p[k]), 0.05) << k;  // usable: near the truth
    if (k < from) EXPECT_EQ(st, uncapped.status[k]) << k;
    if (k >= from && k < to) {
      EXPECT_LE(capped.iterations[k], 1) << k;
      if (capped.qp_status[k] == CART_MHE_QP_MAX_ITER) {
        EXPECT_TRUE(st == CART_MHE_QP_ITERATION_LIMIT || st == CART_MHE_QP_FAILED)
            << k << ": " << cart_mhe_status_string(st);
        limited += st == CART_MHE_QP_ITERATION_LIMIT;
        failed += st == CART_MHE_QP_FAILED;
      } else {
        EXPECT_EQ(st, CART_MHE_SOLVED) << k;
      }
    }
    if (k >= to + 3) EXPECT_EQ(st, CART_MHE_SOLVED) << k << ": the cap is lifted";
  }
  EXPECT_GE(limited + failed, 1);
  // the estimate back at the uncapped run's by the end
  EXPECT_LT(std::fabs(capped.c_hat.back() - uncapped.c_hat.back()), 0.05);
  std::printf("cap 1 over samples %d..%d (the uncapped run's most: %d iterations at %d): %d "
              "QP_ITERATION_LIMIT, %d QP_FAILED; final friction estimate %.3f (uncapped %.3f)\n",
              from, to - 1, most, at, limited, failed, capped.c_hat.back(), uncapped.c_hat.back());
}
