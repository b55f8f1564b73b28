#include "reference.hpp"

#include <stdexcept>

extern "C" {
#include "pendulum_model.h"
#include "scal_model.h"
#include "vehicle_model.h"
}

ModelFns model_fns(const std::string& name) {
  ModelFns m;
  if (name == "pendulum") { m.nx = PENDULUM_NX; m.nu = PENDULUM_NU; m.np = PENDULUM_NP; m.f = pendulum_f; m.f_jac = pendulum_f_jac; }
  else if (name == "vehicle") { m.nx = VEHICLE_NX; m.nu = VEHICLE_NU; m.np = VEHICLE_NP; m.f = vehicle_f; m.f_jac = vehicle_f_jac; }
  else if (name == "scal") { m.nx = SCAL_NX; m.nu = SCAL_NU; m.np = SCAL_NP; m.f = scal_f; m.f_jac = scal_f_jac; }
  else throw std::runtime_error("no test model " + name);
  return m;
}

TestPoint test_point(const std::string& model) {
  if (model == "pendulum") return {{0.1, 0.5, -0.2, 0.3}, {2.0}, {}};
  if (model == "vehicle") {
    const double Re = 0.344, v = 10.0;
    // A slight left turn at 10 m/s, driving torque on the rear, light braking.
    return {{0.2, 0.05, v, 0.1, 0.05, 0.01, 0.005, 0.0, 0.0, v / Re * 1.002, v / Re * 0.999,
             v / Re * 1.01, v / Re * 1.008, 0.02, 0.0},
            {0.05, 300.0, -20.0, -20.0, -10.0, -10.0},
            {0.0, 0.3}};  // straight road, friction 0.3 (the paper's icy road)
  }
  if (model == "scal") return {{1.0}, {}, {-0.5, 0.25}};
  throw std::runtime_error("no test point for " + model);
}

namespace {
using Vec = std::vector<double>;
template <class F>
void rk4(F rhs, Vec& y, double H, int steps) {
  const double h = H / steps;
  const std::size_t n = y.size();
  Vec k1(n), k2(n), k3(n), k4(n), t(n);
  for (int s = 0; s < steps; ++s) {
    rhs(y, k1);
    for (std::size_t i = 0; i < n; ++i) t[i] = y[i] + 0.5 * h * k1[i];
    rhs(t, k2);
    for (std::size_t i = 0; i < n; ++i) t[i] = y[i] + 0.5 * h * k2[i];
    rhs(t, k3);
    for (std::size_t i = 0; i < n; ++i) t[i] = y[i] + h * k3[i];
    rhs(t, k4);
    for (std::size_t i = 0; i < n; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}
}  // namespace

Vec reference_end(const ModelFns& m, const TestPoint& t, double H, int steps) {
  Vec y = t.x;
  rk4([&](const Vec& x, Vec& d) { m.f(x.data(), t.u.data(), t.p.data(), d.data()); }, y, H, steps);
  return y;
}

void reference_sens(const ModelFns& m, const TestPoint& t, double H, int steps, Vec& x_end,
                    Vec& S) {
  const int nx = m.nx, nv = m.nx + m.nu + m.np;
  Vec y(nx + nx * nv, 0.0);
  for (int i = 0; i < nx; ++i) y[i] = t.x[i];
  for (int i = 0; i < nx; ++i) y[nx + i + nx * i] = 1.0;
  Vec jx(nx * nx), ju(nx * (m.nu ? m.nu : 1)), jp(nx * (m.np ? m.np : 1));
  rk4([&](const Vec& z, Vec& d) {
        std::fill(jx.begin(), jx.end(), 0.0);
        std::fill(ju.begin(), ju.end(), 0.0);
        std::fill(jp.begin(), jp.end(), 0.0);
        m.f_jac(z.data(), t.u.data(), t.p.data(), d.data(), jx.data(), ju.data(), jp.data());
        for (int c = 0; c < nv; ++c)
          for (int r = 0; r < nx; ++r) {
            double s = 0;
            for (int k = 0; k < nx; ++k) s += jx[r + nx * k] * z[nx + k + nx * c];
            if (c >= nx && c < nx + m.nu) s += ju[r + nx * (c - nx)];
            if (c >= nx + m.nu) s += jp[r + nx * (c - nx - m.nu)];
            d[nx + r + nx * c] = s;
          }
      },
      y, H, steps);
  x_end.assign(y.begin(), y.begin() + nx);
  S.assign(y.begin() + nx, y.end());
}
