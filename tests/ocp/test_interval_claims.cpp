// The preparation's round 1 (generator/kernels/templates/interval_claims.c): every
// interval is shot exactly once at any thread count; a thread done with its block takes
// a slow thread's last intervals (a suffix of that block); the epoch's wrap clears the
// flags.
#include <gtest/gtest.h>

#include "interval_claims_harness.h"

namespace {

struct Round {
  int team = 0, shooter[CLAIMS_N] = {}, count[CLAIMS_N] = {};
};

Round run(int threads, int slow_thread, long slow_ns) {
  Round r;
  r.team = claims_round(threads, slow_thread, slow_ns, r.shooter, r.count);
  return r;
}

void expect_each_once(const Round& r) {
  for (int t = 0; t < CLAIMS_N; ++t) {
    EXPECT_EQ(r.count[t], 1) << "task " << t;
    EXPECT_GE(r.shooter[t], 0) << "task " << t;
  }
}

TEST(IntervalClaims, EveryTaskOnceAtOneToFourThreads) {
  for (int threads = 1; threads <= 4; ++threads)
    for (int round = 0; round < 50; ++round) expect_each_once(run(threads, -1, 0));
}

TEST(IntervalClaims, OneThreadShootsAllInOrder) {
  const Round r = run(1, -1, 0);
  ASSERT_EQ(r.team, 1);
  expect_each_once(r);
  for (int t = 0; t < CLAIMS_N; ++t) EXPECT_EQ(r.shooter[t], 0);
}

// Thread 0 sleeps 20 ms before each task it shoots, so thread 1 is done with its own
// block long before it: it takes thread 0's tasks from the end of that block, and thread
// 0 keeps a prefix of it (none at all when thread 1 was there first).
TEST(IntervalClaims, AFastThreadTakesTheSlowOnesLastTasks) {
  const Round r = run(2, 0, 20000000L);
  ASSERT_EQ(r.team, 2);
  expect_each_once(r);
  const int half = CLAIMS_N / 2;
  for (int t = half; t < CLAIMS_N; ++t) EXPECT_EQ(r.shooter[t], 1) << "thread 1's own task " << t;
  int kept = 0;
  while (kept < half && r.shooter[kept] == 0) ++kept;
  EXPECT_LT(kept, half) << "thread 1 took none of thread 0's tasks";
  for (int t = kept; t < half; ++t) EXPECT_EQ(r.shooter[t], 1) << "task " << t;
}

TEST(IntervalClaims, TheEpochsWrapClearsTheFlags) {
  claims_set_epoch(1000000000);
  const Round r = run(2, -1, 0);
  EXPECT_EQ(claims_epoch(), 1);
  expect_each_once(r);
  // the next epoch (2) finds flags set to 1 by the round just done: taken again
  expect_each_once(run(2, -1, 0));
}

}  // namespace
