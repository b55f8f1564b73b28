// One chain-of-masses RTI solver in closed loop (compiled once per n_masses / N, see
// CMakeLists.txt: CHAIN_SOLVER names the solver); writes its report row (a JSON array
// of one object) to argv[1]; then bench_common.hpp's loop options. Run by bench_rti,
// which merges the rows.
#include <fstream>
#include <string>

#include "bench_common.hpp"
#include "chain_model.h"
#include "plant.hpp"

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define STR2(a) #a
#define STR(a) STR2(a)
#define HDR(a) STR(a.h)
#include HDR(CHAIN_SOLVER)
#define F(name) CAT(CHAIN_SOLVER, CAT(_, name))
#define U(name) CAT(CHAIN_SOLVER_UC, CAT(_, name))

namespace {
F(solver) s;
}

int main(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) bench::parse_option(i, argc, argv);
  const int M = (CHAIN_NX + 3) / 6, nx = CHAIN_NX, ny = 3 * M + 3;
  // the chain stretched along x from the anchor to the end mass at (1, 0, 0), at rest;
  // the controller holds the end there while the chain falls and swings
  std::vector<double> x0(nx, 0.0), yref(ny, 0.0), yrefN(ny - 3, 0.0);
  for (int i = 0; i < M; ++i) x0[3 * i] = (i + 1.0) / M;
  yref[0] = yrefN[0] = 1.0;
  auto plant = [](std::vector<double>& x, const std::vector<double>& u) {
    rk4_plant([](const double* a, const double* b, double* f) { chain_f(a, b, nullptr, f); }, x, u, 0.1, 20);
  };
  const int samples = U(N) >= 80 ? 100 : 200;
  std::string name = std::string("chain_m") + std::to_string(M) + "_n" + std::to_string(U(N));
  nlohmann::json row = bench::run(
      name.c_str(), U(N), nx, U(NZ), U(NC), sizeof s, x0, 3,
      samples,
      [&](std::vector<double>& x) {
        F(init)(&s);
        if (bench::options().max_qp_iterations > 0) F(set_max_qp_iterations)(&s, bench::options().max_qp_iterations);
        F(set_state_guess)(&s, -1, x.data());
        for (int k = 0; k < U(N); ++k) F(set_reference)(&s, k, yref.data());
        F(set_reference)(&s, U(N), yrefN.data());
      },
      [] { F(prepare)(&s); },
      [](std::vector<double>& x, std::vector<double>& u) { F(feedback)(&s, x.data(), u.data()); },
      [] { F(shift)(&s); }, plant, &s.qp_iterations, {0.1, {}});
  row["n_masses"] = M;
  if (argc > 1) std::ofstream(argv[1]) << nlohmann::json::array({row}).dump(2) << "\n";
  return 0;
}
