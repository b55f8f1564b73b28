// What the machine gives two threads at the moment of a benchmark run, so that a
// speedup can be read against it: this shared VM's second virtual CPU is at times as
// fast as the first, at times much slower, and a cache line between them takes from
// a hundred nanoseconds to several hundred. Neither is visible in the load average.
#pragma once

namespace rtigen::bench {

struct MachineProbe {
  // A cache line passed back and forth between two spinning threads: the median over
  // batches of the mean round trip, ns.
  double round_trip_ns = 0;
  // A fixed compute loop (independent floating-point chains in registers, about 0.2 ms):
  // its time on one thread alone, and the slower and the faster of two threads running
  // it at the same time, us.
  double alone_us = 0, together_slow_us = 0, together_fast_us = 0;
};

// Takes a few milliseconds; all zeros on a machine with one processor.
MachineProbe probe_machine();

}  // namespace rtigen::bench
