#include "machine_probe.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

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

// A 32 x 32 matrix product accumulated 24 times, its operands in L1: about 0.13 ms here,
// bound by the floating-point units and the loads and stores, which two hyperthreads of
// one core share. (An earlier probe, eight multiply-add chains, keeps at most half the
// units busy, and it did not separate the host's states.)
// The result is returned so that the loop is not optimised away.
double compute_loop() {
  constexpr int n = 32;
  std::vector<double> a(n * n), b(n * n), c(n * n, 0.0);
  for (int i = 0; i < n * n; ++i) {
    a[i] = 1e-3 * (i % 97);
    b[i] = 1e-4 * (i % 89);
  }
  for (int r = 0; r < 24; ++r)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double bkj = b[k + n * j];
        for (int i = 0; i < n; ++i) c[i + n * j] += a[i + n * k] * bkj;
      }
  return c[5] + c[n * n - 1];
}

// The calling thread may run on every processor while it lives: an OpenMP binding
// (OMP_PROC_BIND) pins the solvers' master thread to one, and the probe's threads, the
// master and one it starts, would then share it and pass the line once a time slice.
class AnyProcessor {
 public:
  AnyProcessor() {
#ifdef __linux__
    saved_ok_ = pthread_getaffinity_np(pthread_self(), sizeof saved_, &saved_) == 0;
    cpu_set_t all;
    CPU_ZERO(&all);
    const unsigned n = std::thread::hardware_concurrency();
    for (unsigned c = 0; c < n && c < CPU_SETSIZE; ++c) CPU_SET(c, &all);
    pthread_setaffinity_np(pthread_self(), sizeof all, &all);
#endif
  }
  ~AnyProcessor() {
#ifdef __linux__
    if (saved_ok_) pthread_setaffinity_np(pthread_self(), sizeof saved_, &saved_);
#endif
  }
  AnyProcessor(const AnyProcessor&) = delete;
  AnyProcessor& operator=(const AnyProcessor&) = delete;

 private:
#ifdef __linux__
  cpu_set_t saved_;
  bool saved_ok_ = false;
#endif
};

// Batches of round trips, kTrips each. The first ones are not counted: they end once a
// batch is quick, or at the cap. Until then the two threads share a processor: the
// OpenMP runtime's workers spin for some 10-90 ms after a parallel region (the probe
// runs right after the benchmark's runs), and a pinned caller (see AnyProcessor) would
// share its processor for good. Then kBatches counted ones. Returns the median of the
// counted batches' mean trip, ns, -1 if the cap came first.
double round_trip_ns() {
  constexpr int kBatches = 20, kTrips = 200, kMaxBatches = 100000;
  constexpr double kCapUs = 1e6, kQuickBatchUs = 200;  // 1 us a trip: no time slices
  std::atomic<int> ball{0};
  std::atomic<bool> stop{false};
  std::thread partner([&] {
    AnyProcessor any;
    for (int i = 0; i < kMaxBatches * kTrips; ++i) {
      while (ball.load(std::memory_order_acquire) != 2 * i + 1)
        if (stop.load(std::memory_order_relaxed)) return;
      ball.store(2 * i + 2, std::memory_order_release);
    }
  });
  std::vector<double> batch;
  const auto start = Clock::now();
  bool settled = false, capped = false;
  for (int b = 0; b < kMaxBatches && int(batch.size()) < kBatches && !capped; ++b) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kTrips && !capped; ++k) {
      const int i = b * kTrips + k;
      ball.store(2 * i + 1, std::memory_order_release);
      // the clock read once in 4096 spins, so that it does not lengthen the trips
      for (unsigned spins = 1; ball.load(std::memory_order_acquire) != 2 * i + 2; ++spins)
        if (spins % 4096 == 0 && since_us(start) >= kCapUs) {
          capped = true;
          break;
        }
    }
    const double us = since_us(t0);
    if (capped) break;
    if (settled) batch.push_back(us * 1e3 / kTrips);
    settled = settled || us < kQuickBatchUs;
  }
  stop.store(true, std::memory_order_relaxed);
  partner.join();
  return batch.empty() ? -1.0 : median(batch);
}

// The loop on this thread alone, then on it and another at once (both start on one
// flag once both are running, so that their loops overlap): alone, slower, faster, us.
void loop_alone_and_together(double out[3]) {
  volatile double sink = 0;
  {
    const auto t0 = Clock::now();
    sink = sink + compute_loop();
    out[0] = since_us(t0);
  }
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
  std::thread other([&] {
    AnyProcessor any;
    r1 = timed(1);
  });
  while (!ready.load(std::memory_order_acquire)) {
  }
  go.store(true, std::memory_order_release);
  const double r0 = timed(0);
  other.join();
  sink = sink + r0 + r1;
  out[1] = std::max(t[0], t[1]);
  out[2] = std::min(t[0], t[1]);
}

}  // namespace

MachineProbe probe_machine() {
  MachineProbe p;
  if (std::thread::hardware_concurrency() < 2) return p;
  AnyProcessor any;
  p.round_trip_ns = round_trip_ns();
  std::vector<double> alone, slow, fast;
  for (int i = 0; i < 3; ++i) {
    double o[3];
    loop_alone_and_together(o);
    alone.push_back(o[0]);
    slow.push_back(o[1]);
    fast.push_back(o[2]);
  }
  p.alone_us = median(alone);
  p.together_slow_us = median(slow);
  p.together_fast_us = median(fast);
  return p;
}

}  // namespace rtigen::bench
