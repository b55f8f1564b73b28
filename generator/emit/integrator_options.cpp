#include "emit/integrator_options.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rtigen::emit {

std::optional<IntegratorMethod> parse_integrator_method(std::string_view name) {
  if (name == "gl1") return IntegratorMethod::GaussLegendre1;
  if (name == "gl2") return IntegratorMethod::GaussLegendre2;
  if (name == "radau3") return IntegratorMethod::RadauIIA3;
  if (name == "rk4") return IntegratorMethod::RK4;
  return std::nullopt;
}

const char* integrator_method_name(IntegratorMethod m) {
  switch (m) {
    case IntegratorMethod::GaussLegendre1: return "gl1";
    case IntegratorMethod::GaussLegendre2: return "gl2";
    case IntegratorMethod::RadauIIA3: return "radau3";
    case IntegratorMethod::RK4: return "rk4";
  }
  return "?";
}

void validate(const IntegratorOptions& o) {
  if (o.steps < 1) throw std::invalid_argument("integrator: --steps must be >= 1");
  if (o.newton < 1 && !butcher_tableau(o.method).is_explicit)
    throw std::invalid_argument("integrator: --newton must be >= 1 for an implicit method");
  if (o.intervals < 1) throw std::invalid_argument("integrator: --intervals must be >= 1");
  if (!(o.interval_length > 0) || !std::isfinite(o.interval_length))
    throw std::invalid_argument("integrator: --interval must be a positive number");
}

ButcherTableau butcher_tableau(IntegratorMethod m) {
  // Coefficients computed in long double, then rounded once to double.
  ButcherTableau t;
  switch (m) {
    case IntegratorMethod::GaussLegendre1:
      t.stages = 1; t.order = 2;
      t.A = {0.5}; t.b = {1.0}; t.c = {0.5};
      break;
    case IntegratorMethod::GaussLegendre2: {
      const long double r = std::sqrt(3.0L) / 6.0L;
      t.stages = 2; t.order = 4;
      t.A = {0.25, double(0.25L - r), double(0.25L + r), 0.25};
      t.b = {0.5, 0.5};
      t.c = {double(0.5L - r), double(0.5L + r)};
      break;
    }
    case IntegratorMethod::RadauIIA3: {
      const long double s6 = std::sqrt(6.0L);
      t.stages = 3; t.order = 5;
      t.A = {double((88 - 7 * s6) / 360), double((296 - 169 * s6) / 1800),
             double((-2 + 3 * s6) / 225),
             double((296 + 169 * s6) / 1800), double((88 + 7 * s6) / 360),
             double((-2 - 3 * s6) / 225),
             double((16 - s6) / 36), double((16 + s6) / 36), double(1.0L / 9)};
      t.b = {t.A[6], t.A[7], t.A[8]};
      t.c = {double((4 - s6) / 10), double((4 + s6) / 10), 1.0};
      break;
    }
    case IntegratorMethod::RK4:
      t.stages = 4; t.order = 4; t.is_explicit = true;
      t.A = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1, 0};
      t.b = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
      t.c = {0, 0.5, 0.5, 1};
      break;
  }
  return t;
}

IntegratorCost integrator_cost(const IntegratorOptions& o, int nx, int nu, int np, bool sens,
                               long f_ops, long f_jac_ops, int nq) {
  const ButcherTableau t = butcher_tableau(o.method);
  const long nd = nx - (t.is_explicit ? 0 : nq);  // the Newton system's states
  if (!o.param_sens) np = 0;  // no p columns then (f still depends on p)
  // sensitivity columns: the Newton system's states, u, p (a quadrature state's is e_q)
  const long s = t.stages, n = s * nd, nv = nd + nu + np, NX = nx;
  IntegratorCost c;
  const long stage_state = 2 * s * NX;  // one X_i
  auto lu_flops = [](long m) {
    long fl = m * m;  // max search (abs and compare counted as one)
    for (long k = 0; k < m; ++k) fl += 1 + (m - k - 1) + 2 * (m - k - 1) * (m - k - 1);
    return fl;
  };
  // two stages: block elimination (irk_implicit.c), E and the Schur complement C
  // factorised, E inverted with the sensitivities' row length (nv rounded up to 4)
  const bool block2 = !t.is_explicit && s == 2;
  const long nvr = (nv + 3) / 4 * 4;
  auto lu = [&]() {
    c.lu_factorizations++;
    if (block2)
      c.linalg_flops += 2 * lu_flops(nd) + 2 * nd * nd * nvr + 2 * nd * nd + 2 * nd;
    else
      c.linalg_flops += lu_flops(n) + s * s * NX * NX + n;  // plus forming M
  };
  // block2: two products with E^-1, one solve with C, the mixing (a x I) Z
  auto solve = [&](long nrhs) {
    c.linalg_flops += nrhs * (block2 ? 6 * nd * nd + 8 * nd : 2 * n * n);
  };
  for (int step = 0; step < o.steps; ++step) {
    if (t.is_explicit) {
      for (long i = 0; i < s; ++i) {
        long nonzero_a = 0;
        for (long j = 0; j < i; ++j) nonzero_a += t.A[i * s + j] != 0;
        c.linalg_flops += 2 * nonzero_a * NX;
        if (sens) {
          c.f_jac_calls++;
          c.linalg_flops += nv * (2 * nonzero_a * NX + 2 * NX * NX) + (nu + np) * NX;
        } else {
          c.f_calls++;
        }
      }
      c.linalg_flops += 2 * s * NX * (sens ? 1 + nv : 1);
      continue;
    }
    for (int it = 0; it < o.newton; ++it) {
      c.linalg_flops += s * stage_state;
      if (it == 0 && !(sens && step > 0) && !(o.reuse_lu && step == 0)) {
        c.f_jac_calls += s;
        lu();
      } else {
        c.f_calls += s;
      }
      c.linalg_flops += 2 * n;  // residual and update
      solve(1);
    }
    if (sens) {
      c.linalg_flops += s * stage_state;
      c.f_jac_calls += s;
      lu();
      c.linalg_flops += s * (step == 0 ? 0 : 2 * NX * NX * nv) + s * NX * (nu + np);
      solve(nv);
      c.linalg_flops += 2 * s * NX * nv;
    }
    c.linalg_flops += 2 * s * NX;
  }
  c.model_ops = c.f_calls * f_ops + c.f_jac_calls * f_jac_ops;
  return c;
}

}  // namespace rtigen::emit
