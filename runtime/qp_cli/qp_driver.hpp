#pragma once
// Solve a Maros-Meszaros problem with the dense kernels: dual active set (proximal when P
// is singular), falling back to the dense interior-point method when that fails.
#include <string>
#include <vector>

#include "mm_reader.hpp"

extern "C" {
#include "qp_common.h"
}

namespace rtigen::qp {

struct DenseSolveOptions {
  bool allow_fallback = true;  // try the interior-point method if the active set fails
  bool force_ipm = false;      // interior point only
  int max_iter = 0;            // 0: kernel default
};

struct DenseSolveResult {
  int status = RTI_QP_BAD_INPUT;  // rti_qp_status
  int solver = RTI_QP_SOLVER_NONE;
  int active_set_status = RTI_QP_BAD_INPUT;  // status of the active-set attempt
  int iterations = 0;
  int prox_iterations = 0;
  std::vector<double> x, lam;  // lam: [bounds (n); rows (m)]
  double objective = 0.0;      // including objective_constant
  rti_qp_kkt kkt{};
  double seconds = 0.0;
};

DenseSolveResult solve_dense(const MarosMeszarosProblem& p, const DenseSolveOptions& o = {});

const char* status_name(int status);  // "solved", "infeasible", "max_iterations", ...
const char* solver_name(int solver);  // "active_set", "proximal_active_set", "ipm"

}  // namespace rtigen::qp
