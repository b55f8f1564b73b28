#include "machine_probe.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace rtigen::bench {
namespace {

using Clock = std::chrono::steady_clock;

double since_us(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Eight independent multiply-add chains, about 0.2 ms on this machine's cores; the
// result is returned so that the loop is not optimised away.
double compute_loop() {
  double x[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  for (int i = 0; i < 100000; ++i)
    for (double& v : x) v = v * 0.999999 + 1e-6;
  double s = 0;
  for (double v : x) s += v;
  return s;
}

double round_trip_ns() {
  constexpr int kBatches = 20, kTrips = 200;
  std::atomic<int> ball{0};
  std::thread partner([&] {
    for (int i = 0; i < kBatches * kTrips; ++i) {
      while (ball.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      ball.store(2 * i + 2, std::memory_order_release);
    }
  });
  std::vector<double> batch;
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kTrips; ++k) {
      const int i = b * kTrips + k;
      ball.store(2 * i + 1, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != 2 * i + 2) {
      }
    }
    batch.push_back(since_us(t0) * 1e3 / kTrips);
  }
  partner.join();
  return median(batch);
}

}  // namespace

MachineProbe probe_machine() {
  MachineProbe p;
  // two spinning threads on one processor would pass the line once a time slice
  if (std::thread::hardware_concurrency() < 2) return p;
  p.round_trip_ns = round_trip_ns();
  volatile double sink = 0;
  {
    const auto t0 = Clock::now();
    sink = sink + compute_loop();
    p.alone_us = since_us(t0);
  }
  // both threads start on one flag once both are running, so that their loops overlap
  std::atomic<bool> go{false}, ready{false};
  double t[2] = {0, 0};
  auto timed = [&](int k) {
    if (k == 1) ready.store(true, std::memory_order_release);
    while (!go.load(std::memory_order_acquire)) {
    }
    const auto t0 = Clock::now();
    const double r = compute_loop();
    t[k] = since_us(t0);
    return r;
  };
  double r1 = 0;
  std::thread other([&] { r1 = timed(1); });
  while (!ready.load(std::memory_order_acquire)) {
  }
  go.store(true, std::memory_order_release);
  const double r0 = timed(0);
  other.join();
  sink = sink + r0 + r1;
  p.together_slow_us = std::max(t[0], t[1]);
  p.together_fast_us = std::min(t[0], t[1]);
  return p;
}

}  // namespace rtigen::bench
