#include <gtest/gtest.h>

#include "timing_stats.hpp"

using rtigen::sim::timing_stats;

TEST(TimingStats, EmptyIsAllZero) {
  auto s = timing_stats({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.median_us, 0.0);
  EXPECT_EQ(s.p99_us, 0.0);
  EXPECT_EQ(s.max_us, 0.0);
}

TEST(TimingStats, OddAndEvenMedianInMicroseconds) {
  EXPECT_DOUBLE_EQ(timing_stats({3000, 1000, 2000}).median_us, 2.0);
  EXPECT_DOUBLE_EQ(timing_stats({4000, 1000, 3000, 2000}).median_us, 2.5);
}

TEST(TimingStats, P99IsNearestRank) {
  std::vector<std::int64_t> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i * 1000);  // 1..1000 us, shuffled below
  std::reverse(v.begin(), v.end());
  auto s = timing_stats(v);
  EXPECT_DOUBLE_EQ(s.p99_us, 990.0);  // ceil(0.99*1000) = 990th value
  EXPECT_DOUBLE_EQ(s.p999_us, 999.0);  // ceil(0.999*1000) = 999th value
  EXPECT_DOUBLE_EQ(s.max_us, 1000.0);
  EXPECT_DOUBLE_EQ(s.min_us, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_us, 500.5);
  std::vector<std::int64_t> hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  EXPECT_DOUBLE_EQ(timing_stats(hundred).p99_us, 0.099);  // the 99th, not the 100th
  // Fewer than 100 samples: p99 is the maximum.
  EXPECT_DOUBLE_EQ(timing_stats({1000, 5000, 2000}).p99_us, 5.0);
}

TEST(TimingStats, OutlierMovesMaxNotMedian) {
  std::vector<std::int64_t> v(999, 10000);
  v.push_back(50000000);
  auto s = timing_stats(v);
  EXPECT_DOUBLE_EQ(s.median_us, 10.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 10.0);
  EXPECT_DOUBLE_EQ(s.max_us, 50000.0);
}
