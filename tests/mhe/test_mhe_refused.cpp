// A refused measurement entry enters the MHE's window with weight 0 (mhe_gate.c): on
// a linear system the MHE with the QR arrival-cost update is the Kalman filter, so from
// the sample after a refusal on, its estimates must be those of the Kalman filter that
// leaves the refused entries out of its update (to rounding). A stale copy of the last
// measurement in the window, or an arrival cost that took the refused row in, would
// differ. Also: a frame refused whole, a NaN frame, and the streak rule.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "lti2_mhe.h"

namespace {

lti2_mhe_solver s;
constexpr int N = LTI2_MHE_N, T = 60;
constexpr double kSv[2] = {0.1, 0.2}, kSw = 0.5;
using Vec = Eigen::Vector2d;

struct Data {
  std::vector<Vec> y;  // per sample: pos, vel
};

Data simulate(const Eigen::Matrix2d& Ad, const Vec& Bd) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  Data d;
  Vec x(n01(rng), n01(rng));
  for (int k = 0; k <= T; ++k) {
    d.y.push_back(Vec(x(0) + kSv[0] * n01(rng), x(1) + kSv[1] * n01(rng)));
    x = Ad * x + Bd * (kSw * n01(rng));
  }
  return d;
}

// The Kalman filter from the arrival cost's prior (0, I), measuring entry i at sample k
// only where use(k, i).
template <class Use>
std::vector<Vec> kalman(const Eigen::Matrix2d& Ad, const Vec& Bd, const Data& d, Use use) {
  std::vector<Vec> out;
  Vec xp = Vec::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
  for (int k = 0; k <= T; ++k) {
    for (int i = 0; i < 2; ++i) {  // the entries' noises are independent: one at a time
      if (!use(k, i)) continue;
      const Vec K = P.col(i) / (P(i, i) + kSv[i] * kSv[i]);
      xp += K * (d.y[k](i) - xp(i));
      P -= K * P.row(i);
    }
    out.push_back(xp);
    xp = Ad * xp;
    P = Ad * P * Ad.transpose() + Bd * (kSw * kSw) * Bd.transpose();
  }
  return out;
}

void discretisation(Eigen::Matrix2d& Ad, Vec& Bd) {
  ASSERT_EQ(lti2_mhe_init(&s), 0);
  ASSERT_EQ(lti2_mhe_prepare(&s), 0);
  Ad = Eigen::Map<const Eigen::Matrix2d>(s.A);
  Bd = Eigen::Map<const Vec>(s.B);
}

// The MHE over the data, y[k] given to feedback as faulty(k, y); the estimates, and
// after every feedback its status and get_refused.
struct MheRun {
  std::vector<Vec> est;
  std::vector<int> status;
  std::vector<std::vector<int>> refused;
};

template <class Faulty>
MheRun run_mhe(const Data& d, Faulty faulty) {
  MheRun r;
  EXPECT_EQ(lti2_mhe_init(&s), 0);
  for (int k = 0; k < N; ++k) {
    double ref[LTI2_MHE_NY] = {d.y[k](0), d.y[k](1), 0.0};
    EXPECT_EQ(lti2_mhe_set_reference(&s, k, ref), 0);
  }
  const double w_applied[1] = {0.0};
  for (int t = N; t <= T; ++t) {
    double y[2] = {d.y[t](0), d.y[t](1)}, est[2];
    faulty(t, y);
    EXPECT_EQ(lti2_mhe_prepare(&s), 0);
    r.status.push_back(lti2_mhe_feedback(&s, y, w_applied, est));
    const int* ref = lti2_mhe_get_refused(&s);
    r.refused.push_back(std::vector<int>(ref, ref + 3));
    r.est.push_back(Vec(est[0], est[1]));
    EXPECT_EQ(lti2_mhe_shift(&s), 0);
  }
  return r;
}

double worst_after(const MheRun& r, const std::vector<Vec>& kf, int from) {
  double worst = 0;
  for (int t = from; t <= T; ++t)
    for (int i = 0; i < 2; ++i)
      worst = std::max(worst, std::fabs(r.est[t - N](i) - kf[t](i)) / (1 + std::fabs(kf[t](i))));
  return worst;
}

}  // namespace

TEST(MheRefused, FaultFreeItIsTheKalmanFilter) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const MheRun r = run_mhe(d, [](int, double*) {});
  for (int st : r.status) EXPECT_EQ(st, 0);
  EXPECT_LE(worst_after(r, kalman(Ad, Bd, d, [](int, int) { return true; }), N), 1e-8);
}

TEST(MheRefused, OneEntryFarFromItsPredictionHasWeightZero) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const int t0 = 20;  // the position 1e4 sigmas off at t0: refused, the velocity used
  const MheRun r = run_mhe(d, [&](int t, double* y) {
    if (t == t0) y[0] += 1e3;
  });
  const std::vector<Vec> kf = kalman(Ad, Bd, d, [&](int k, int i) { return !(k == t0 && i == 0); });
  EXPECT_EQ(r.status[t0 - N], LTI2_MHE_IMPLAUSIBLE_INPUT);
  EXPECT_EQ(r.refused[t0 - N], (std::vector<int>{2, 0, 0}));
  for (int t = N; t <= T; ++t)
    if (t != t0) EXPECT_EQ(r.status[t - N], 0) << t;
  EXPECT_EQ(lti2_mhe_refused_samples(&s), 1);
  const double worst = worst_after(r, kf, t0 + 1);
  std::printf("a refused position at sample %d: worst relative difference to the Kalman filter "
              "without it, after it: %.2e; at it: %.2e\n",
              t0, worst, (r.est[t0 - N] - kf[t0]).norm());
  EXPECT_LE(worst, 1e-8);
  // at the refused sample the entry counts as its prediction: close to the filter's
  EXPECT_LE((r.est[t0 - N] - kf[t0]).norm(), 0.1);
  // the filter that took the glitch is far from it: the check sees a wrong weight
  Data glitched = d;
  glitched.y[t0](0) += 1e3;
  const std::vector<Vec> took = kalman(Ad, Bd, glitched, [](int, int) { return true; });
  EXPECT_GT((r.est[t0 + 1 - N] - took[t0 + 1]).norm(), 1.0);
}

TEST(MheRefused, TheWindowHoldsTheRefusedEntryWithWeightZeroUntilItLeaves) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const int t0 = 20;
  ASSERT_EQ(lti2_mhe_init(&s), 0);
  const double w_applied[1] = {0.0};
  for (int t = 0; t <= t0 + N; ++t) {
    double y[2] = {d.y[t](0) + (t == t0 ? 1e3 : 0.0), d.y[t](1)}, est[2];
    ASSERT_EQ(lti2_mhe_prepare(&s), 0);
    lti2_mhe_feedback(&s, y, w_applied, est);
    ASSERT_EQ(lti2_mhe_shift(&s), 0);
    for (int k = 0; k < N; ++k) {  // stage k holds the sample t - (N - 1 - k)
      const int* w = lti2_mhe_get_measurement_weights(&s, k);
      const bool refused = t - (N - 1 - k) == t0;
      EXPECT_EQ(w[0], refused ? 0 : 1) << "sample " << t << " stage " << k;
      EXPECT_EQ(w[1], 1) << "sample " << t << " stage " << k;
      EXPECT_EQ(w[2], 1) << "sample " << t << " stage " << k;
    }
  }
}

TEST(MheRefused, AFrameRefusedWholeAndANanFrameHaveWeightZero) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const int t0 = 20, t1 = 35;  // both entries far off at t0 (the frame), NaN at t1
  const MheRun r = run_mhe(d, [&](int t, double* y) {
    if (t == t0) y[0] = y[1] = 1e3;
    if (t == t1) y[1] = std::nan("");
  });
  const std::vector<Vec> kf = kalman(Ad, Bd, d, [&](int k, int) { return k != t0 && k != t1; });
  EXPECT_EQ(r.status[t0 - N], LTI2_MHE_IMPLAUSIBLE_INPUT);
  EXPECT_EQ(r.refused[t0 - N], (std::vector<int>{3, 3, 0}));
  EXPECT_EQ(r.status[t1 - N], LTI2_MHE_NAN_INPUT);
  EXPECT_EQ(r.refused[t1 - N], (std::vector<int>{3, 3, 0}));
  for (int t = N; t <= T; ++t)
    if (t != t0 && t != t1) EXPECT_EQ(r.status[t - N], 0) << t;
  for (int t = t0 + 1; t <= T; ++t)  // at t1 the fallback (feedback solved nothing)
    if (t != t1) EXPECT_LE((r.est[t - N] - kf[t]).norm(), 1e-8 * (1 + kf[t].norm())) << t;
}

TEST(MheRefused, AfterAStreakOfRefusalsAJumpIsFollowed) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const int t0 = 20;  // the position jumps by 5e2 (5e3 sigmas) for good at t0
  const MheRun r = run_mhe(d, [&](int t, double* y) {
    if (t >= t0) y[0] += 5e2;
  });
  for (int t = t0; t < t0 + LTI2_MHE_GATE_STREAK; ++t) {
    EXPECT_EQ(r.status[t - N], LTI2_MHE_IMPLAUSIBLE_INPUT) << t;
    EXPECT_EQ(r.refused[t - N][0], 2) << t;
  }
  // then used (the gate disarmed until the innovations are back inside it): followed
  const int t1 = t0 + LTI2_MHE_GATE_STREAK;
  for (int t = t1; t < t1 + N; ++t) EXPECT_EQ(r.refused[t - N][0], 0) << t;
  EXPECT_GT(r.est[t1 + N - 1 - N](0), 250.0);
}

TEST(MheRefused, NoStreakLetsThroughAJumpBeyondTheLooseGate) {
  Eigen::Matrix2d Ad;
  Vec Bd;
  discretisation(Ad, Bd);
  const Data d = simulate(Ad, Bd);
  const int t0 = 20;  // 1e4 m (1e5 sigmas) for 20 samples: never physical, always refused
  const MheRun r = run_mhe(d, [&](int t, double* y) {
    if (t >= t0 && t < t0 + 20) y[0] += 1e4;
  });
  for (int t = t0; t < t0 + 20; ++t) EXPECT_EQ(r.refused[t - N][0], 2) << t;
  // the window without those positions is the Kalman filter without them, from the
  // first sample used on (at a refused one the entry counts as its prediction)
  const std::vector<Vec> kf =
      kalman(Ad, Bd, d, [&](int k, int i) { return !(i == 0 && k >= t0 && k < t0 + 20); });
  for (int t = t0 + 20; t <= T; ++t) {
    EXPECT_EQ(r.status[t - N], 0) << t;
    EXPECT_LE((r.est[t - N] - kf[t]).norm(), 1e-8 * (1 + kf[t].norm())) << t;
  }
}
