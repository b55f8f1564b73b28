// For every model: the compiled generated f and Jacobians agree with the DAG interpreter
// run on Ceres Jets (1e-10 relative) at 100 random points, with central finite
// differences of the compiled f, and their structural zeros are zeros of the Jets; the
// pendulum and the crane also against the hand-written physics.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "chain_model.h"
#include "crane_model.h"
#include "dsl/frontend.hpp"
#include "pendulum_model.h"
#include "reference_physics.hpp"
#include "symbolic/interpreter.hpp"
#include "vehicle_model.h"

namespace {

constexpr int kMaxVars = 48;
using Jet = ceres::Jet<double, kMaxVars>;

using Fn = std::function<void(const double*, const double*, const double*, double*)>;
using JacFn = std::function<void(const double*, const double*, const double*, double*, double*,
                                 double*, double*)>;

struct Box {
  std::vector<double> lo, hi;  // x, u, p concatenated
};

void check_model(const std::string& file, Fn f, JacFn jac, const Box& box) {
  rtigen::dsl::Program prog = rtigen::dsl::parse_file(std::string(RTIGEN_SOURCE_DIR) + "/models/" + file);
  const rtigen::model::Model& m = prog.models.front();
  const int nx = m.nx(), nu = m.nu(), np = m.np(), nv = nx + nu + np;
  ASSERT_LE(nv, kMaxVars);
  ASSERT_EQ(static_cast<int>(box.lo.size()), nv);
  std::mt19937 rng(42);
  double worst_jet = 0, worst_fd = 0;
  for (int point = 0; point < 100; ++point) {
    std::vector<double> z(nv);
    for (int i = 0; i < nv; ++i)
      z[i] = std::uniform_real_distribution<double>(box.lo[i], box.hi[i])(rng);
    // Jets through the interpreter.
    std::vector<Jet> vals(m.graph->num_variables(), Jet(0.0));
    std::vector<rtigen::model::Symbol> syms = m.states;
    syms.insert(syms.end(), m.controls.begin(), m.controls.end());
    syms.insert(syms.end(), m.params.begin(), m.params.end());
    for (int i = 0; i < nv; ++i) vals[m.graph->node(syms[i].var).ivalue] = Jet(z[i], i);
    std::vector<Jet> ref = rtigen::sym::evaluate<Jet>(*m.graph, m.xdot, vals);
    // The compiled code.
    std::vector<double> xdot(nx), xdot2(nx), A(nx * nx, 0.0), B(nx * std::max(nu, 1), 0.0),
        P(nx * std::max(np, 1), 0.0);
    const double *x = z.data(), *u = z.data() + nx, *p = z.data() + nx + nu;
    f(x, u, p, xdot.data());
    jac(x, u, p, xdot2.data(), A.data(), B.data(), P.data());
    for (int i = 0; i < nx; ++i) {
      double scale = 1 + std::fabs(ref[i].a);
      EXPECT_NEAR(xdot[i], ref[i].a, 1e-10 * scale) << file << " f" << i;
      EXPECT_EQ(xdot[i], xdot2[i]);
      for (int j = 0; j < nv; ++j) {
        double got = j < nx ? A[i + nx * j] : j < nx + nu ? B[i + nx * (j - nx)] : P[i + nx * (j - nx - nu)];
        double want = ref[i].v[j];
        double err = std::fabs(got - want) / (1 + std::fabs(want));
        worst_jet = std::max(worst_jet, err);
        EXPECT_LE(err, 1e-10) << file << " d f" << i << " / d v" << j;
      }
    }
    // Central differences of the compiled f, relative to the Jacobian's scale.
    for (int j = 0; j < nv; ++j) {
      std::vector<double> zp = z, zm = z, fp(nx), fm(nx);
      double h = 1e-6 * (1 + std::fabs(z[j]));
      zp[j] += h;
      zm[j] -= h;
      f(zp.data(), zp.data() + nx, zp.data() + nx + nu, fp.data());
      f(zm.data(), zm.data() + nx, zm.data() + nx + nu, fm.data());
      for (int i = 0; i < nx; ++i) {
        double fd = (fp[i] - fm[i]) / (2 * h), want = ref[i].v[j];
        double err = std::fabs(fd - want) / (1 + std::fabs(want));
        worst_fd = std::max(worst_fd, err);
        EXPECT_LE(err, 1e-5) << file << " FD d f" << i << " / d v" << j;
      }
    }
  }
  std::printf("%s: nx %d nu %d np %d, worst Jacobian error vs Jets %.2e, vs central differences %.2e\n",
              file.c_str(), nx, nu, np, worst_jet, worst_fd);
}

}  // namespace

TEST(ModelFunctions, Pendulum) {
  check_model("pendulum.rti", pendulum_f, pendulum_f_jac, {{-2, -3.2, -5, -10, -50}, {2, 3.2, 5, 10, 50}});
  // and the hand-written physics
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> d(-2, 2);
  for (int k = 0; k < 100; ++k) {
    double x[4] = {d(rng), d(rng), d(rng), d(rng)}, u[1] = {10 * d(rng)}, a[4], b[4];
    pendulum_f(x, u, nullptr, a);
    rtigen::reference::pendulum_rhs(x, u, b);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + std::fabs(b[i])));
  }
}

TEST(ModelFunctions, Crane) {
  check_model("crane.rti", crane_f, crane_f_jac,
              {{-1, -1, 0.3, -1, -0.5, -2, -10, -10}, {1, 1, 1.2, 1, 0.5, 2, 10, 10}});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int k = 0; k < 100; ++k) {
    double x[6] = {d(rng), d(rng), 0.8 + 0.3 * d(rng), d(rng), 0.5 * d(rng), d(rng)};
    double u[2] = {10 * d(rng), 10 * d(rng)}, a[6], b[6];
    crane_f(x, u, nullptr, a);
    rtigen::reference::crane_rhs(x, u, b);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1 + std::fabs(b[i])));
  }
}

TEST(ModelFunctions, Vehicle) {
  // Around straight driving at 10 m/s: ey, epsi, vx, vy, dpsi, r, p, wx, wy, om[4], delta, t;
  // ddelta, Ta, Tb[4]; kappa_r, mu.
  const double om = 10 / 0.344;
  check_model("vehicle.rti", vehicle_f, vehicle_f_jac,
              {{-1, -0.2, 8, -0.5, -0.3, -0.05, -0.05, -0.2, -0.2, om - 2, om - 2, om - 2, om - 2, -0.1, 0,
                -0.5, 0, -500, -500, -500, -500, -0.01, 0.2},
               {1, 0.2, 12, 0.5, 0.3, 0.05, 0.05, 0.2, 0.2, om + 2, om + 2, om + 2, om + 2, 0.1, 20, 0.5,
                1000, 0, 0, 0, 0, 0.01, 1.0}});
}

TEST(ModelFunctions, Chain) {
  Box b;
  const int nx = CHAIN_NX;
  for (int i = 0; i < nx; ++i) {
    b.lo.push_back(-1);
    b.hi.push_back(1);
  }
  for (int i = 0; i < CHAIN_NU; ++i) {
    b.lo.push_back(-1);
    b.hi.push_back(1);
  }
  check_model("chain.rti", chain_f, chain_f_jac, b);
}
