#pragma once
// The closed loop of the fault-injection test (fault_injection.hpp) and the bounds of the
// output contract it checks.
//
// The plant: the solver's own model (its generated right-hand side, the model's
// interface) integrated by RK4 over each sample with the control feedback wrote, whatever
// the status; a spatial model in its independent variable (its f is d x / d s). The
// measurement is the plant's state. An MHE drives no plant: its inputs are those of its
// fault-free loop, replayed.
//
// The hard state bounds: the generated header lists each path constraint with its name
// and kind; a hard one named after a state of the model bounds that state, with the
// solver's current values (lbh, ubh per stage, lbhN, ubhN at node N).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rtigen_interface.h"

namespace rtigen::test {

struct StateBound {
  int row;        // the constraint's index in its list (path or terminal)
  int state;      // the state it bounds
  bool terminal;  // of the terminal list (node N)
};

// The hard state bounds of a solver (see the file's comment).
inline std::vector<StateBound> hard_state_bounds(const std::string& header,
                                                 const rtigen_model_interface& model) {
  std::vector<StateBound> found;
  std::ifstream in(header);
  EXPECT_TRUE(in.good()) << header;
  const std::regex entry(R"(^ \*   (\d+) ([^:]+): hard\b)");
  bool terminal = false;
  for (std::string l; std::getline(in, l) && l != " */";) {
    if (l.find("Terminal constraints") != std::string::npos) terminal = true;
    std::smatch m;
    if (!std::regex_search(l, m, entry)) continue;
    for (int i = 0; i < model.nx; ++i)
      if (m[2] == model.state_names[i]) found.push_back({std::stoi(m[1]), i, terminal});
  }
  return found;
}

// One sample of the plant: RK4, 100 steps over the interval length h (the vehicle's tyres
// are stiff: its plant in rtigen-sim steps 1 ms).
inline void plant_step(const rtigen_model_interface& m, double h, const double* u,
                       const double* p, std::vector<double>& x) {
  const int n = m.nx, steps = 100;
  const double dt = h / steps;
  std::vector<double> k1(n), k2(n), k3(n), k4(n), t(n);
  for (int s = 0; s < steps; ++s) {
    m.f(x.data(), u, p, k1.data());
    for (int i = 0; i < n; ++i) t[i] = x[i] + 0.5 * dt * k1[i];
    m.f(t.data(), u, p, k2.data());
    for (int i = 0; i < n; ++i) t[i] = x[i] + 0.5 * dt * k2[i];
    m.f(t.data(), u, p, k3.data());
    for (int i = 0; i < n; ++i) t[i] = x[i] + dt * k3[i];
    m.f(t.data(), u, p, k4.data());
    for (int i = 0; i < n; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

// Within [lo, hi] up to the QP's tolerance (relative to the bound); NaN is not.
inline bool within(double v, double lo, double hi) {
  return v >= lo - 1e-6 * (1 + std::fabs(lo)) && v <= hi + 1e-6 * (1 + std::fabs(hi));
}

// The contract on the plan a solver reports (get_state, get_control): finite; every
// stage's controls within their bounds; the hard state bounds at the nodes that are the
// solver's (an NMPC: 1..N, node 0 is the measurement; an MHE: every node). Returns
// what is wrong, empty if nothing.
template <class A>
std::string plan_violation(const typename A::S& s, const std::vector<StateBound>& bounds) {
  for (int i = 0; i < (A::N + 1) * A::nx; ++i)
    if (!std::isfinite(s.x[i])) return "x[" + std::to_string(i) + "] not finite";
  for (int i = 0; i < A::nz; ++i)
    if (!std::isfinite(s.u[i])) return "u[" + std::to_string(i) + "] not finite";
  for (int k = 0; k < A::N; ++k)
    for (int i = 0; i < A::nup; ++i) {
      const int j = k * A::nv + i;
      if (!within(s.u[j], s.lbu[j], s.ubu[j]))
        return "control " + std::to_string(i) + " of stage " + std::to_string(k) + " = " +
               std::to_string(s.u[j]) + " outside [" + std::to_string(s.lbu[j]) + ", " +
               std::to_string(s.ubu[j]) + "]";
    }
  for (const StateBound& b : bounds)
    for (int k = A::mhe ? 0 : 1; k <= A::N; ++k) {
      if (b.terminal != (k == A::N)) continue;
      const double v = s.x[k * A::nx + b.state];
      const double lo = b.terminal ? s.lbhN[b.row] : s.lbh[k * A::nhp + b.row];
      const double hi = b.terminal ? s.ubhN[b.row] : s.ubh[k * A::nhp + b.row];
      if (!within(v, lo, hi))
        return "state " + std::to_string(b.state) + " at node " + std::to_string(k) + " = " +
               std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]";
    }
  return "";
}

}  // namespace rtigen::test
