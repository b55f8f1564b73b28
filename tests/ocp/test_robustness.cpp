// Bad input never corrupts the solver, and the real-time loop never touches the heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <type_traits>
#include <cstdlib>
#include <limits>
#include <set>
#include <utility>

#include "heap_counter.hpp"
#include "pendulum_model.h"
#include "pendulum_swingup.h"

namespace {
pendulum_swingup_solver s;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

void start(std::vector<double>& x) {
  ASSERT_EQ(pendulum_swingup_init(&s), 0);
  x = {0, 0.5, 0, 0};
  ASSERT_EQ(pendulum_swingup_set_state_guess(&s, -1, x.data()), 0);
}
}  // namespace

TEST(Robustness, NoHeapAllocationIn1000Samples) {
  std::vector<double> x, u(1);
  start(x);
  rtigen::test::HeapCount heap;
  for (int k = 0; k < 1000; ++k) {
    pendulum_swingup_prepare(&s);
    pendulum_swingup_feedback(&s, x.data(), u.data());
    pendulum_swingup_shift(&s);
    x[1] *= 0.99;
  }
  EXPECT_EQ(heap.allocations(), 0);
}

TEST(Robustness, NaNOrInfInputsAreRejectedAndTheSolverStaysUsable) {
  std::vector<double> x, u(1), u_ref(1);
  // Reference: a clean run of two samples.
  start(x);
  ASSERT_EQ(pendulum_swingup_prepare(&s), 0);
  ASSERT_EQ(pendulum_swingup_feedback(&s, x.data(), u_ref.data()), 0);

  start(x);
  ASSERT_EQ(pendulum_swingup_prepare(&s), 0);
  for (double bad : {kNaN, kInf, -kInf}) {
    std::vector<double> xb = x;
    xb[2] = bad;
    EXPECT_EQ(pendulum_swingup_feedback(&s, xb.data(), u.data()), PENDULUM_SWINGUP_NAN_INPUT);
    std::vector<double> yref(PENDULUM_SWINGUP_NY, 0.0);
    yref[1] = bad;
    EXPECT_EQ(pendulum_swingup_set_reference(&s, 3, yref.data()), PENDULUM_SWINGUP_NAN_INPUT);
    std::vector<double> W(PENDULUM_SWINGUP_NY * PENDULUM_SWINGUP_NY, 1.0);
    W[0] = bad;
    EXPECT_EQ(pendulum_swingup_set_weight(&s, -1, W.data()), PENDULUM_SWINGUP_NAN_INPUT);
    double lo[1] = {bad}, hi[1] = {1};
    EXPECT_EQ(pendulum_swingup_set_control_bounds(&s, -1, lo, hi),
              bad != bad ? PENDULUM_SWINGUP_NAN_INPUT : (lo[0] > hi[0] ? PENDULUM_SWINGUP_BAD_ARGUMENT : 0));
  }
  // Restore the control bounds the -inf case may have widened: the file's [-40, 40].
  double lo[1] = {-40}, hi[1] = {40};
  ASSERT_EQ(pendulum_swingup_set_control_bounds(&s, -1, lo, hi), 0);
  EXPECT_EQ(pendulum_swingup_set_reference(&s, PENDULUM_SWINGUP_N + 1, x.data()),
            PENDULUM_SWINGUP_BAD_ARGUMENT);
  // The same good call after all that gives the clean run's answer.
  ASSERT_EQ(pendulum_swingup_feedback(&s, x.data(), u.data()), 0);
  EXPECT_NEAR(u[0], u_ref[0], 1e-12);
}

TEST(Robustness, FeedbackWithoutPrepareIsAnError) {
  std::vector<double> x, u(1);
  start(x);
  EXPECT_EQ(pendulum_swingup_feedback(&s, x.data(), u.data()), PENDULUM_SWINGUP_NOT_PREPARED);
  EXPECT_STREQ(pendulum_swingup_status_string(PENDULUM_SWINGUP_NOT_PREPARED), "not_prepared");
}

TEST(Robustness, TheHeapCounterSeesAllocations) {
  // The zero above means something only if the interposed malloc counts.
  rtigen::test::HeapCount heap;
  std::vector<double>* v = new std::vector<double>(100);
  long n = heap.allocations();
  delete v;
  EXPECT_GE(n, 2);
}

// shift moves the QP's active set with the plan: a bound of stage k + 1 becomes the same
// bound of stage k, stage 0's leave, the last stage keeps its own. The swing-up from
// hanging down saturates the force along most of the horizon, so there is a set to move.
TEST(Robustness, ShiftMovesTheActiveSetWithThePlan) {
  ASSERT_EQ(pendulum_swingup_init(&s), 0);
  std::vector<double> x = {0, 3.14159, 0, 0}, u(1);
  ASSERT_EQ(pendulum_swingup_set_state_guess(&s, -1, x.data()), 0);
  ASSERT_EQ(pendulum_swingup_prepare(&s), 0);
  ASSERT_EQ(pendulum_swingup_feedback(&s, x.data(), u.data()), 0);
  const int nv = PENDULUM_SWINGUP_NV, nz = PENDULUM_SWINGUP_NZ;
  const int nstages = PENDULUM_SWINGUP_N * nv;  // then the terminal slacks, which stay
  std::set<std::pair<int, int>> before, expected, after;
  for (int i = 0; i < s.qp.nact; ++i) before.insert({s.qp.act[i], s.qp.side[i]});
  int moved = 0;
  for (auto [c, side] : before) {
    ASSERT_LT(c, nz + PENDULUM_SWINGUP_NC);
    if (c >= nz) continue;  // the soft rows are inactive here
    if (c >= nstages) {
      expected.insert({c, side});
      continue;
    }
    if (c >= nv) expected.insert({c - nv, side}), ++moved;
    if (c / nv == PENDULUM_SWINGUP_N - 1) expected.insert({c, side});
  }
  ASSERT_GE(moved, 5) << "the swing-up saturates the force over several stages";
  ASSERT_EQ(pendulum_swingup_shift(&s), 0);
  for (int i = 0; i < s.qp.nact; ++i) {
    after.insert({s.qp.act[i], s.qp.side[i]});
    EXPECT_EQ(s.qp.cstate[s.qp.act[i]], 1);
  }
  EXPECT_EQ(after, expected);
  // and the next sample runs from it
  EXPECT_EQ(pendulum_swingup_prepare(&s), 0);
  EXPECT_EQ(pendulum_swingup_feedback(&s, x.data(), u.data()), 0);
}

// shift moves the integrator's warm starts with the plan, as rti_integrator_ms_shift
// does: interval k starts from what interval k + 1 left (its stages, its Newton
// matrix's LU and whether they are valid), the last interval from its own. The solver
// keeps the memories in a ring (integ.iv[(integ_first + k) % N]) and turns it.
TEST(Robustness, ShiftMovesTheWarmStartsWithThePlan) {
  using Memory = decltype(s.integ.iv[0]);
  const int n = PENDULUM_SWINGUP_N;
  auto memory = [&](int k) -> const Memory& { return s.integ.iv[(s.integ_first + k) % n]; };
  auto same_warm_start = [](const Memory& a, const Memory& b) {
    return std::memcmp(a.K, b.K, sizeof a.K) == 0 && std::memcmp(a.M, b.M, sizeof a.M) == 0 &&
           std::memcmp(a.piv, b.piv, sizeof a.piv) == 0 && a.warm == b.warm &&
           a.lu_valid == b.lu_valid && a.lu_block == b.lu_block;
  };
  ASSERT_EQ(pendulum_swingup_init(&s), 0);
  std::vector<double> x = {0, 3.14159, 0, 0}, u(1);
  ASSERT_EQ(pendulum_swingup_set_state_guess(&s, -1, x.data()), 0);
  for (int sample = 0; sample < 5; ++sample) {  // the ring turns past its start
    ASSERT_EQ(pendulum_swingup_prepare(&s), 0);
    ASSERT_EQ(pendulum_swingup_feedback(&s, x.data(), u.data()), 0);
    std::vector<std::remove_cv_t<std::remove_reference_t<Memory>>> before;
    for (int k = 0; k < n; ++k) before.push_back(memory(k));
    if (sample < 2) {  // the first linearisation is the same on every interval
      ASSERT_EQ(pendulum_swingup_shift(&s), 0);
      continue;
    }
    ASSERT_NE(std::memcmp(before[0].K, before[1].K, sizeof before[0].K), 0)
        << "the intervals' stages differ, so a memory left in place would show";
    ASSERT_EQ(pendulum_swingup_shift(&s), 0);
    for (int k = 0; k + 1 < n; ++k)
      EXPECT_TRUE(same_warm_start(memory(k), before[k + 1])) << "sample " << sample << ", interval " << k;
    EXPECT_TRUE(same_warm_start(memory(n - 1), before[n - 1])) << "sample " << sample;
    EXPECT_TRUE(memory(n - 1).warm) << "the last interval starts warm";
  }
}
