// What the machine gives two threads at the moment of a benchmark run, so that a
// speedup can be read against it. This shared VM's two virtual CPUs behave at times as
// two cores and at times as two hyperthreads of one: then a second thread of
// floating-point work slows the first by a third to double, and no code gets near a
// speedup of two. As two cores, they run at full speed at times and at times at about half
// (the host's other loads on their hyperthreads), which slows the arithmetic but not
// the exchanges between the threads. That changes within seconds and is not visible
// in the load average. A cache line between them takes from 70 ns to several hundred.
#pragma once

namespace rtigen::bench {

struct MachineProbe {
  // A cache line passed back and forth between two spinning threads: the median over
  // batches of the mean round trip, ns; -1 if no batch ended within the probe's time
  // cap of 1 s (the two threads were given one processor for good). It runs first, so
  // the loops below run once the two threads have a processor each.
  double round_trip_ns = -1;
  // A fixed compute loop (a small matrix product in L1, as bound by the floating-point
  // units' throughput as the solvers' kernels are), the median of three: its time on
  // one thread alone, and the slower and the faster of two threads running it at the
  // same time, us.
  double alone_us = 0, together_slow_us = 0, together_fast_us = 0;
  // together_slow_us / alone_us: about 1 when the two threads have a core each.
  double sharing() const { return alone_us > 0 ? together_slow_us / alone_us : 0; }
};

// Above this sharing() the two threads were not on two cores of their own.
constexpr double kTwoCoresMaxSharing = 1.25;

// Above this multiple of a benchmark's fastest round trip the two cores were far apart
// (here: 72-120 ns near, 320-400 ns far, e.g. on two dies of the host), and every line
// the solvers' threads pass each other costs three to five times as much.
constexpr double kNearMaxRoundTripRatio = 2.0;

// Takes a few milliseconds once the OpenMP workers stop spinning (up to ~0.1 s after a
// parallel region), 1 s at most; the defaults on a machine with one processor. Its
// threads run on any of the process's processors, whatever binding the caller has.
MachineProbe probe_machine();

}  // namespace rtigen::bench
