#include "timing_stats.hpp"

#include <algorithm>
#include <cmath>

namespace rtigen::sim {

double nearest_rank(const std::vector<std::int64_t>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  // rank = ceil(q*n), 1-based; the small epsilon keeps 0.99*100 from rounding up to 100.
  double r = std::ceil(q * static_cast<double>(sorted.size()) - 1e-9);
  std::size_t rank = static_cast<std::size_t>(std::max(1.0, r));
  rank = std::min(rank, sorted.size());
  return static_cast<double>(sorted[rank - 1]);
}

TimingStats timing_stats(std::vector<std::int64_t> ns) {
  TimingStats s;
  s.count = ns.size();
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  const std::size_t n = ns.size();
  const double median_ns = (n % 2 == 1) ? static_cast<double>(ns[n / 2])
                                        : 0.5 * (static_cast<double>(ns[n / 2 - 1]) +
                                                 static_cast<double>(ns[n / 2]));
  long double sum = 0.0L;
  for (std::int64_t v : ns) sum += static_cast<long double>(v);
  s.median_us = median_ns * 1e-3;
  s.p99_us = nearest_rank(ns, 0.99) * 1e-3;
  s.p999_us = nearest_rank(ns, 0.999) * 1e-3;
  s.max_us = static_cast<double>(ns.back()) * 1e-3;
  s.min_us = static_cast<double>(ns.front()) * 1e-3;
  s.mean_us = static_cast<double>(sum / static_cast<long double>(n)) * 1e-3;
  return s;
}

}  // namespace rtigen::sim
