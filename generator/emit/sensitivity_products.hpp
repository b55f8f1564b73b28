#pragma once
// The implicit integrators' sensitivity products, emitted for the model's Jacobian
// sparsity: the right-hand sides R = [J_i S + (0 | df_i/du | df_i/dp)]_i of a step's
// sensitivity solve, and S += sum_i hb_i dK_i after it (irk_implicit.c). A loop over
// all of J with a test per entry, table look-ups for the row order and a remainder
// per row spent most of its instructions on other things than the products; here
// each row is a fixed list of products with literal offsets, the structural zeros of
// df/dx, df/du and df/dp left out. The sums are taken in the loops' order (increasing
// state index), so the results are theirs.
//
// Emitted C, before irk_implicit.c in a unit:
//   static void <p>_irk_sens_rhs(<p>_integrator *ws, <p>_int first_step);
//   static void <p>_irk_sens_accumulate(<p>_integrator *ws);
#include <string>
#include <vector>

#include "symbolic/sparsity.hpp"

namespace rtigen::emit {

struct SensitivityLayout {
  int nx = 0, nu = 0, np = 0, stages = 1;
  std::vector<int> dyn, quad;  // the Newton system's states, then the quadrature ones
  int nvr = 0;                 // row length of S and R (RTI_IRK_NVR)
  bool param_sens = false;     // df/dp columns carried (RTI_IRK_SENS_P)
  // structural patterns of df/dx (nx x nx), df/du (nx x nu), df/dp (nx x np); a
  // pattern with rows == 0 is taken as dense
  sym::Sparsity jx, ju, jp;
};

// Throws std::invalid_argument for inconsistent sizes.
std::string sensitivity_products(const std::string& prefix, const SensitivityLayout& l);

}  // namespace rtigen::emit
