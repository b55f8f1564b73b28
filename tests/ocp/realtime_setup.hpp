#pragma once
// What a real-time engineer does to a control process before its loop (--realtime of the
// benchmarks): lock every page in memory and fault in the pages a call will touch (the
// solver structs are static and zeroed by init, so locking the mapped pages faults them
// in; the stack below the current frame is touched), keep the process on one CPU (only
// for a run at one thread: OpenMP's team needs its cores), and run it SCHED_FIFO (only
// at one thread too: an OpenMP team spinning at a real-time priority, OMP_WAIT_POLICY=
// active, on a machine with fewer free cores than threads waits for a thread that the
// spinning one keeps off its core; bench_vehicle hung so at 2 threads). Each
// step is taken when the process may and skipped quietly otherwise; the result names
// what was done ("mlockall stack cpu1 fifo50"), for the report beside the figures.
// OMP_WAIT_POLICY=active must be in the environment at start (the OpenMP runtime reads
// it when it loads).
#include <sched.h>
#include <sys/mman.h>

#include <cstddef>
#include <string>

namespace bench {

// The stack a solver call may use below main's frame: touched once, locked with the rest.
constexpr std::size_t kPrefaultStack = 1 << 20;

inline void prefault_stack() {
  volatile unsigned char stack[kPrefaultStack];
  for (std::size_t i = 0; i < kPrefaultStack; i += 4096) stack[i] = 0;
}

inline std::string realtime_setup(bool one_thread) {
  std::string done;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) done += " mlockall";
  prefault_stack();
  done += " stack";
  cpu_set_t set;
  if (one_thread && sched_getaffinity(0, sizeof set, &set) == 0) {
    int cpu = -1;  // the last CPU allowed: the one the system's housekeeping uses least
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpu = c;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (cpu >= 0 && sched_setaffinity(0, sizeof set, &set) == 0) done += " cpu" + std::to_string(cpu);
  }
  // a middle priority: above every normal process, below the kernel's own threads
  sched_param sp{};
  sp.sched_priority = 50;
  if (one_thread && sched_setscheduler(0, SCHED_FIFO, &sp) == 0) done += " fifo50";
  return done.empty() ? "none" : done.substr(1);
}

}  // namespace bench
