#pragma once
// One generated integrator variant, driven through type-erased wrappers (the table
// variants.inc is written by irk_testgen at build time).
#include <cstddef>
#include <string>
#include <vector>

struct Variant {
  const char* prefix;
  const char* model;
  const char* method;
  int order, steps, newton;
  double interval;
  int intervals, nx, nu, np;
  std::size_t ws_bytes, ms_bytes;
  void (*init)(void*);
  int (*integrate)(void*, const double*, const double*, const double*, double*);
  int (*integrate_sens)(void*, const double*, const double*, const double*, double*, double*,
                        double*, double*);
  void (*ms_init)(void*);
  int (*ms_set_threads)(void*, int);
  int (*integrate_ms)(void*, const double*, const double*, const double*, double*, double*,
                      double*, double*);
  double (*newton_step)(const void*);
  void (*ms_shift)(void*);
  double (*ms_newton_step)(const void*, int interval);
  long lu_per_interval, f_jac_per_interval, f_per_interval, linalg_flops;
};

const Variant* find_variant(const std::string& prefix);  // nullptr if absent
std::vector<const Variant*> variants_of(const std::string& model, const std::string& method);

// A workspace of the right size, aligned for doubles.
struct Workspace {
  std::vector<double> mem;
  explicit Workspace(std::size_t bytes) : mem(bytes / sizeof(double) + 8) {}
  void* get() { return mem.data(); }
};
