#pragma once
// The terminal weight from the discrete-time algebraic Riccati equation: the model is
// discretised over one shooting interval and linearised at a stated point, the stage
// least-squares cost is mapped to (Q, S, R) there, and P solves
//   P = Q + A'PA - (A'PB + S)(R + B'PB)^-1 (B'PA + S').
// The terminal residual rN(x) then gets the weight WN with rN_x' WN rN_x = P (exact when
// rN_x has full column rank, else the least-squares fit, reported as `residual`).
#include <vector>

#include "ocp/ocp.hpp"

namespace rtigen::ocp {

struct RiccatiResult {
  std::vector<double> P;   // nx x nx, column-major
  std::vector<double> WN;  // nyN x nyN, column-major
  std::vector<double> A, B;  // the discretised linearisation (column-major)
  int iterations = 0;
  double residual = 0.0;  // |rN_x' WN rN_x - P|_max
};

// Throws diag::Error at the terminal statement when the iteration does not converge
// (e.g. an unstabilisable pair that the weights cannot see past).
RiccatiResult terminal_weight_from_riccati(const Problem& problem);

// One interval of the model's linearisation by fine RK4 on the variational equations
// (used here and by tests): x_next, A = d x_next/dx, B = d x_next/du.
void discretise(const model::Model& m, const std::vector<double>& x, const std::vector<double>& u,
                const std::vector<double>& p, double h, int substeps, std::vector<double>& x_next,
                std::vector<double>& A, std::vector<double>& B);

}  // namespace rtigen::ocp
