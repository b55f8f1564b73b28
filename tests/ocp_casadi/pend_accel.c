/* The pendulum on a cart's accelerations (dv/dt, domega/dt) as a user's external C
 * function for tests/ocp_casadi/external.rti, with its Jacobian by hand: in = (theta,
 * omega, F), out[2], jac[2 x 3] column-major (jac[i + 2 j] = d out_i / d in_j). The
 * model's header declares both, so the compiler checks them against the generated calls. */
#include <math.h>

#include "pend_ext_model.h"

#define PEND_M 1.0
#define PEND_MB 0.1
#define PEND_L 0.8
#define PEND_G 9.81

void pend_ext_accel(const double *in, double *out)
{
  const double th = in[0], om = in[1], F = in[2], s = sin(th), c = cos(th);
  const double den = PEND_M + PEND_MB - PEND_MB * c * c;
  out[0] = (-PEND_MB * PEND_L * s * om * om + PEND_MB * PEND_G * c * s + F) / den;
  out[1] = (-PEND_MB * PEND_L * c * s * om * om + F * c + (PEND_M + PEND_MB) * PEND_G * s) /
           (PEND_L * den);
}

void pend_ext_accel_jac(const double *in, double *jac)
{
  const double th = in[0], om = in[1], F = in[2], s = sin(th), c = cos(th);
  const double den = PEND_M + PEND_MB - PEND_MB * c * c, dden = 2 * PEND_MB * c * s;
  const double nv = -PEND_MB * PEND_L * s * om * om + PEND_MB * PEND_G * c * s + F;
  const double nw = -PEND_MB * PEND_L * c * s * om * om + F * c + (PEND_M + PEND_MB) * PEND_G * s;
  const double nv_th = -PEND_MB * PEND_L * c * om * om + PEND_MB * PEND_G * (c * c - s * s);
  const double nw_th = -PEND_MB * PEND_L * (c * c - s * s) * om * om - F * s + (PEND_M + PEND_MB) * PEND_G * c;
  jac[0] = (nv_th * den - nv * dden) / (den * den);
  jac[1] = (nw_th * den - nw * dden) / (PEND_L * den * den);
  jac[2] = -2 * PEND_MB * PEND_L * s * om / den;
  jac[3] = -2 * PEND_MB * PEND_L * c * s * om / (PEND_L * den);
  jac[4] = 1 / den;
  jac[5] = c / (PEND_L * den);
}
