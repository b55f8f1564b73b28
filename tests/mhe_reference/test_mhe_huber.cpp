// The Huber penalty of the generated MHE (friction.rti): a cart with viscous friction
// coefficient mu (p' = v, v' = F - mu v, mu' = u_mu), position and velocity measured,
// the true mu stepping 0.5 -> 1.0 at sample 200 of 400 (friction_loop.hpp simulates the
// plant with RK4, seeded measurement and actuator noise). Two estimators from the same
// model:
//   fric_huber: huber u_mu rho 8 sigma 0.05 (u_mu = v + wp - wm, v in the least squares
//               with weight 0.05^-2, linear cost 8 (wp + wm)): quadratic for
//               |u_mu| <= rho sigma^2 = 0.02, linear (slope 8) beyond;
//   fric_l2:    measure u_mu sigma 0.05 (the same quadratic weight, everywhere).
// Claims checked:
//  - after the step, the Huber MHE's mu estimate gets within 10% of the new value in
//    fewer samples than the L2 MHE's (the linear tail lets the window put the whole jump
//    into one or two intervals instead of smearing it);
//  - in steady state (samples 100..199: after the initial transient, before the step)
//    the Huber MHE's noise-driven variation of mu stays bounded: std <= 0.025, i.e. half
//    the 10% band of the old value (0.05), so that a 2-sigma noise excursion alone does
//    not leave the band the settling criterion uses; and std <= 2x the L2 MHE's (in the
//    quadratic region the two stage costs coincide; the price of the linear tail is
//    a somewhat noisier estimate, not an unbounded one).
// And one exactness check of the L2 MHE's arrival-cost update (arrival_reference.hpp).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "arrival_reference.hpp"
#include "friction_adapters.hpp"
#include "friction_loop.hpp"

using namespace mheref;

namespace {

struct Figures {
  int samples_to_10pct = -1;  // after the step; -1: never
  double ss_mean = 0, ss_std = 0, ss_max = 0;  // steady state, error of mu
  int failures = 0;
};

template <class S>
Figures figures(const FrictionRun& cfg) {
  auto sp = std::make_unique<S>();  // the solver structs are large: not on the stack
  const FrictionTrace tr = run_friction(*sp, cfg);
  const int N = S::N;  // tr.mu_est[i] is the estimate at sample N + i
  Figures f;
  f.failures = tr.failures;
  for (int t = cfg.step_at; t < cfg.samples; ++t)
    if (std::abs(tr.mu_est[t - N] - cfg.mu_after) <= 0.1 * cfg.mu_after) {
      f.samples_to_10pct = t - cfg.step_at;
      break;
    }
  double s1 = 0, s2 = 0;
  int n = 0;
  for (int t = 100; t < cfg.step_at; ++t) {
    const double e = tr.mu_est[t - N] - cfg.mu_before;
    s1 += e, s2 += e * e, ++n;
    f.ss_max = std::max(f.ss_max, std::abs(e));
  }
  f.ss_mean = s1 / n;
  f.ss_std = std::sqrt(std::max(0.0, s2 / n - f.ss_mean * f.ss_mean));
  return f;
}

}  // namespace

TEST(MheHuber, FasterOnAParameterStepBoundedInSteadyState) {
  for (unsigned seed : {1u, 2u, 3u}) {
    FrictionRun cfg;
    cfg.seed = seed;
    const Figures h = figures<HuberMhe>(cfg), l = figures<L2Mhe>(cfg);
    std::printf("seed %u: mu 0.5 -> 1.0 at sample %d; samples to within 10%% of the new value: "
                "Huber %d, L2 %d\n", seed, cfg.step_at, h.samples_to_10pct, l.samples_to_10pct);
    std::printf("seed %u: steady state (samples 100..199) mu error: Huber mean %+.4f std %.4f "
                "max %.4f | L2 mean %+.4f std %.4f max %.4f\n", seed, h.ss_mean, h.ss_std,
                h.ss_max, l.ss_mean, l.ss_std, l.ss_max);
    EXPECT_EQ(h.failures, 0) << seed;
    EXPECT_EQ(l.failures, 0) << seed;
    ASSERT_GE(h.samples_to_10pct, 0) << "the Huber MHE never reached the new value, seed " << seed;
    ASSERT_GE(l.samples_to_10pct, 0) << "the L2 MHE never reached the new value, seed " << seed;
    EXPECT_LT(h.samples_to_10pct, l.samples_to_10pct) << seed;
    EXPECT_LE(h.ss_std, 0.025) << seed;
    EXPECT_LE(h.ss_std, 2 * l.ss_std) << seed;
  }
}

// The QR arrival-cost update of the L2 MHE (every stage variable in the least squares,
// the stacked matrix tall and of full column rank) equals the marginalisation computed
// with Eigen from the same linearisation: information Pa'Pa and prior.
// One shift of a friction MHE after 60 samples: the generated arrival weight and prior
// against the independent marginalisation (controls from `held` on held at their values).
template <class Mhe, int NY, int NV>
void check_arrival_update(const char* what, int held) {
  auto sp = std::make_unique<Mhe>();
  FrictionRun cfg;
  cfg.samples = 60;
  run_friction(*sp, cfg);
  double est[3];
  ASSERT_EQ(sp->prepare(), 0);
  ASSERT_EQ(sp->feedback(sp->s.x[Mhe::N * 3] + 0.2, 2.0, 1.0, est), 0);
  Eigen::MatrixXd info;
  Eigen::VectorXd xb;
  arrival_ref<3, NY, NV>(sp->s, info, xb, held);
  ASSERT_EQ(sp->shift(), 0);
  Eigen::Map<const Eigen::Matrix3d> Pa(sp->arrival_weight());
  const Eigen::Matrix3d gen = Pa.transpose() * Pa;
  const double ei = (gen - info).cwiseAbs().maxCoeff() / info.cwiseAbs().maxCoeff();
  double ex = 0;
  for (int i = 0; i < 3; ++i)
    ex = std::max(ex, std::abs(sp->s.xbar[i] - xb[i]) / (1 + std::abs(xb[i])));
  std::printf("%s arrival update vs marginalisation: information %.2e, prior %.2e (relative)\n",
              what, ei, ex);
  EXPECT_LE(ei, 1e-10);
  EXPECT_LE(ex, 1e-10);
}

TEST(MheHuber, L2ArrivalUpdateEqualsTheMarginalisation) {
  check_arrival_update<L2Mhe, FRIC_L2_NY, FRIC_L2_NV>("L2", FRIC_L2_NV);
}

TEST(MheHuber, HuberArrivalUpdateEqualsTheMarginalisationWithTheSplitHeld) {
  // The split variables wp, wm (controls 2, 3 after F, u_mu) are held at their values in
  // the update: eliminated, they would absorb the Huber row and drop u_mu's information.
  check_arrival_update<HuberMhe, FRIC_HUBER_NY, FRIC_HUBER_NV>("Huber", 2);
}
