#include "fake_solvers.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <new>

#include "registry.hpp"

extern "C" {
const struct rtigen_model_interface* sim_oscillator_model_interface(void);
const struct rtigen_model_interface* sim_spatial_model_interface(void);
}

namespace simtest {

std::vector<Call>& fake_calls() {
  static std::vector<Call> calls;
  return calls;
}
int& fake_nan_at() {
  static int at = -1;
  return at;
}

namespace {

struct State {
  double yref0 = 0.0;
  int feedbacks = 0;
  int threads = 0;
};

void* placement(void* buffer) { return new (buffer) State(); }
int init(void*) { return 0; }
int init_fails(void*) { return 7; }
const char* status_string(int s) { return s == 0 ? "ok" : s == 1 ? "nan_u" : "init_failed"; }
void get_stats(const void*, int* it, double* kkt, int* qp) {
  *it = 3;
  *kkt = 1e-9;
  *qp = 0;
}
int set_threads(void* s, int n) {
  static_cast<State*>(s)->threads = n;
  return 0;
}
int set_params(void*, int, const double*) { return 0; }

int c_prepare(void*) {
  fake_calls().push_back({"ctrl.prepare", {}, {}});
  return 0;
}
int c_feedback(void* sv, const double* x0, const double*, double* u) {
  State* s = static_cast<State*>(sv);
  fake_calls().push_back({"ctrl.feedback", {x0[0], x0[1]}, {}});
  const int k = s->feedbacks++;
  if (k == fake_nan_at()) {
    u[0] = std::numeric_limits<double>::quiet_NaN();
    return 1;
  }
  u[0] = -4.0 * (x0[0] - s->yref0) - 3.0 * x0[1];
  return 0;
}
int c_shift(void*) {
  fake_calls().push_back({"ctrl.shift", {}, {}});
  return 0;
}
int c_set_reference(void* sv, int stage, const double* yref) {
  if (stage == 0) static_cast<State*>(sv)->yref0 = yref[0];
  return 0;
}

int e_prepare(void*) {
  fake_calls().push_back({"est.prepare", {}, {}});
  return 0;
}
int e_feedback(void*, const double* y, const double* ua, double* xhat) {
  fake_calls().push_back({"est.feedback", {y[0], y[1]}, {ua[0]}});
  xhat[0] = y[0];
  xhat[1] = y[1];
  return 0;
}
int e_shift(void*) {
  fake_calls().push_back({"est.shift", {}, {}});
  return 0;
}

rtigen_solver_interface make(const char* name, int kind, int ny, int nyN, int (*ini)(void*),
                             int (*prep)(void*), int (*fb)(void*, const double*, const double*, double*),
                             int (*sh)(void*)) {
  rtigen_solver_interface s;
  std::memset(&s, 0, sizeof s);
  s.name = name;
  s.model = "sim_oscillator";
  s.kind = kind;
  s.nx = 2;
  s.nu = 1;
  s.np = 0;
  s.N = 10;
  s.ny = ny;
  s.nyN = nyN;
  s.horizon = 1.0;
  s.memory_bytes = sizeof(State);
  s.placement = placement;
  s.init = ini;
  s.prepare = prep;
  s.feedback = fb;
  s.shift = sh;
  s.set_reference = c_set_reference;
  s.set_params = set_params;
  s.set_threads = set_threads;
  s.status_string = status_string;
  s.get_stats = get_stats;
  return s;
}

}  // namespace

const rtigen_solver_interface* fake_nmpc_interface() {
  static const rtigen_solver_interface s =
      make("fake_nmpc", RTIGEN_KIND_NMPC, 3, 2, init, c_prepare, c_feedback, c_shift);
  return &s;
}
const rtigen_solver_interface* fake_mhe_interface() {
  static const rtigen_solver_interface s =
      make("fake_mhe", RTIGEN_KIND_MHE, 2, 0, init, e_prepare, e_feedback, e_shift);
  return &s;
}
const rtigen_solver_interface* fake_broken_interface() {
  static const rtigen_solver_interface s =
      make("fake_broken", RTIGEN_KIND_NMPC, 3, 2, init_fails, c_prepare, c_feedback, c_shift);
  return &s;
}

const rtigen::sim::Registry& test_registry() {
  static const rtigen::sim::Registry r = [] {
    rtigen::sim::Registry reg = rtigen::sim::builtin_registry();  // pendulum, crane
    reg.models["sim_oscillator"] = &sim_oscillator_model_interface;
    reg.models["sim_spatial"] = &sim_spatial_model_interface;
    reg.solvers["fake_nmpc"] = &fake_nmpc_interface;
    reg.solvers["fake_mhe"] = &fake_mhe_interface;
    reg.solvers["fake_broken"] = &fake_broken_interface;
    return reg;
  }();
  return r;
}

}  // namespace simtest
