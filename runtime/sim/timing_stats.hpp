#pragma once
// Order statistics of phase timings, shared by rtigen-sim and the benchmarks.
//
// Input: durations in nanoseconds (std::chrono::steady_clock ticks converted to ns).
// Output: microseconds. Median: the mean of the two middle values for an even count.
// p99: nearest rank, the ceil(0.99*n)-th smallest value (so with fewer than 100 samples it
// is the maximum); p99.9 the same with 0.999. Empty input gives count 0 and all statistics 0.
#include <cstdint>
#include <vector>

namespace rtigen::sim {

struct TimingStats {
  std::size_t count = 0;
  double median_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
  double min_us = 0.0;
};

// Takes the samples by value: it sorts its own copy.
TimingStats timing_stats(std::vector<std::int64_t> ns);

// The nearest-rank q-quantile (0 < q <= 1) of already sorted values, in their unit.
double nearest_rank(const std::vector<std::int64_t>& sorted, double q);

}  // namespace rtigen::sim
