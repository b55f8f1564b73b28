// Sum-up rounding (generator/kernels/rti_rounding.c): hand-computed roundings with and
// without a dwell, the integrality gap they give, and on random relaxed sequences the
// bound of Kirches, Lenders and Manns (2020), gap <= (1/2 + ... + 1/ng) max dt, and the
// dwell (no shift within d intervals of the last).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

extern "C" {
#include "rti_rounding.h"
}

namespace {

// w: two values, four intervals of length 1 (rows: intervals).
const rti_real kW[8] = {0.6, 0.4, 0.6, 0.4, 0.6, 0.4, 0.2, 0.8};
const rti_real kDt[4] = {1, 1, 1, 1};

// The rounding of kW from no previous value with `dwell`: its picks and gap.
void expect_rounding(rti_int dwell, const std::vector<rti_int>& picks, double gap_want) {
  rti_int g[4];
  rti_real gap = -1;
  EXPECT_EQ(rti_sur_round(kW, 4, 2, kDt, dwell, -1, 0, g, &gap), picks[0]);
  EXPECT_EQ(std::vector<rti_int>(g, g + 4), picks) << "dwell " << dwell;
  EXPECT_NEAR(gap, gap_want, 1e-12) << "dwell " << dwell;
}

TEST(SurRounding, HandComputed) {
  // no dwell: deficits before each pick (0.6, 0.4) -> 0; (0.2, 0.8) -> 1; (0.8, 0.2) -> 0;
  // (0.0, 1.0) -> 1; the accumulated differences after: +-0.4, +-0.2, +-0.2, 0.
  expect_rounding(0, {0, 1, 0, 1}, 0.4);
  // dwell 2: interval 1 may not shift (1 interval after the start), interval 2 may:
  // picks 0, 0, 1, 1; differences after each: (-0.4, 0.4), (-0.8, 0.8), (-0.2, 0.2), 0.
  expect_rounding(2, {0, 0, 1, 1}, 0.8);
  // the same with value 1 applied one interval ago: interval 0 must keep it
  rti_real gap = -1;
  EXPECT_EQ(rti_sur_round(kW, 4, 2, kDt, 2, 1, 1, nullptr, &gap), 1);
}

TEST(SurRounding, BadInputIsRefused) {
  rti_real w[2] = {0.5, static_cast<rti_real>(std::nan(""))};
  EXPECT_EQ(rti_sur_round(w, 1, 2, kDt, 0, -1, 0, nullptr, nullptr), -1);
  EXPECT_EQ(rti_sur_round(kW, 4, 0, kDt, 0, -1, 0, nullptr, nullptr), -1);
  EXPECT_EQ(rti_sur_round(kW, 4, 2, kDt, 0, 2, 0, nullptr, nullptr), -1);
}

TEST(SurRounding, RandomSequencesKeepTheBoundAndTheDwell) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int ng = 2 + trial % 5, nk = 1 + trial % 30, dwell = trial % 4;
    std::vector<rti_real> w(nk * ng), dt(nk);
    double dmax = 0;
    for (int j = 0; j < nk; ++j) {
      dt[j] = 0.1 + U(rng);
      dmax = std::max(dmax, static_cast<double>(dt[j]));
      double s = 0;
      for (int i = 0; i < ng; ++i) s += (w[j * ng + i] = U(rng) < 0.3 ? 0 : U(rng));
      for (int i = 0; i < ng; ++i) w[j * ng + i] = s > 0 ? w[j * ng + i] / s : (i == 0);
    }
    std::vector<rti_int> g(nk);
    rti_real gap = -1;
    ASSERT_GE(rti_sur_round(w.data(), nk, ng, dt.data(), dwell, -1, 0, g.data(), &gap), 0);
    // the gap recomputed here from the picks
    double worst = 0;
    std::vector<double> acc(ng, 0.0);
    for (int j = 0; j < nk; ++j)
      for (int i = 0; i < ng; ++i) {
        acc[i] += (w[j * ng + i] - (g[j] == i)) * dt[j];
        worst = std::max(worst, std::abs(acc[i]));
      }
    EXPECT_NEAR(gap, worst, 1e-9);
    int last_shift = 0;
    for (int j = 1; j < nk; ++j)
      if (g[j] != g[j - 1]) {
        EXPECT_GE(j - last_shift, dwell) << "trial " << trial;
        last_shift = j;
      }
    if (dwell <= 1) {
      double bound = 0;
      for (int i = 2; i <= ng; ++i) bound += 1.0 / i;
      EXPECT_LE(gap, bound * dmax + 1e-9) << "trial " << trial << " ng " << ng;
    }
  }
}

}  // namespace
