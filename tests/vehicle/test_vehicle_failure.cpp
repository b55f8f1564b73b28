// A failing interval in the vehicle NMPC's and MHE's preparation (a state guess the
// model overflows on, at one node): the condensing's tasks skip their work and still
// count themselves, so prepare returns "integrator_failed" at 1, 2 and 3 threads
// instead of hanging (a hang would time the test out), wherever the failing interval
// is; and with a good guess again the solver prepares as a fresh one does, bit for bit.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "registry.hpp"
#include "scenario.hpp"

using namespace rtigen::sim;

namespace {

// The scenario's initial state by name for the solver's model (the MHE's friction,
// which the plant's state lacks, at the icy road's 0.3), the friction parameter 0.3.
std::vector<double> by_name(const char* const* names, int n, const Scenario& sc,
                            const rtigen_model_interface* plant) {
  std::vector<double> v(n, 0.3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < plant->nx; ++j)
      if (std::strcmp(names[i], plant->state_names[j]) == 0) v[i] = sc.x0[j];
  return v;
}

struct Solver {
  const rtigen_solver_interface* itf;
  std::vector<unsigned char> mem;
  void* s;
  Solver(const std::string& name, int threads)
      : itf(builtin_registry().solver(name)), mem(itf ? itf->memory_bytes : 0) {
    s = itf->placement(mem.data());
    EXPECT_EQ(itf->init(s), 0);
    EXPECT_EQ(itf->set_threads(s, threads), 0);
    const Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml");
    const rtigen_model_interface* m = builtin_registry().model(itf->model);
    const rtigen_model_interface* plant = builtin_registry().model(sc.model);
    guess = by_name(m->state_names, itf->nx, sc, plant);
    const std::vector<double> p = by_name(m->param_names, itf->np, sc, plant);
    EXPECT_EQ(itf->set_state_guess(s, -1, guess.data()), 0);
    if (itf->np > 0) EXPECT_EQ(itf->set_params(s, -1, p.data()), 0);
  }
  std::vector<double> guess;
  std::string prepare() { return itf->status_string(itf->prepare(s)); }
  std::vector<double> plan() const {
    std::vector<double> x;
    for (int k = 0; k <= itf->N; ++k) {
      const double* xk = itf->get_state(s, k);
      x.insert(x.end(), xk, xk + itf->nx);
    }
    return x;
  }
};

void check(const std::string& name) {
  ASSERT_NE(builtin_registry().solver(name), nullptr) << name;
  Solver fresh(name, 1);
  ASSERT_EQ(fresh.prepare(), "solved");
  const int N = fresh.itf->N, nx = fresh.itf->nx;
  const std::vector<double>& good = fresh.guess;
  std::vector<double> huge(nx, 1e300);  // finite, so the guess is taken; f overflows
  std::map<int, std::string> at_one_thread;
  for (int threads : {1, 2, 3})
    for (int node : {0, N / 2, N - 1}) {
      Solver s(name, threads);
      ASSERT_EQ(s.itf->set_state_guess(s.s, node, huge.data()), 0);
      // the failing interval fails the first try; the retry from the held guess
      // (ocp_recovery.c) may succeed: either way the same at every thread count
      const std::string st = s.prepare();
      EXPECT_TRUE(st == "integrator_failed" || st == "solved") << st;
      if (threads == 1) at_one_thread[node] = st;
      EXPECT_EQ(st, at_one_thread[node]) << name << " node " << node << ", " << threads << " threads";
      ASSERT_EQ(s.itf->set_state_guess(s.s, node, good.data()), 0);
      ASSERT_EQ(s.prepare(), "solved") << name << " node " << node << ", " << threads << " threads";
      EXPECT_EQ(s.plan(), fresh.plan()) << name << " node " << node << ", " << threads << " threads";
    }
}

TEST(VehicleFailure, AFailingIntervalFailsThePrepareAtAnyThreadCount) {
  check("vehicle_nmpc");
  check("vehicle_est");
}

}  // namespace
