/* The DAE integrator (emit/algebraic.hpp) against its ODE form and against central
 * differences: the pendulum on a cart as an index-1 DAE (pend_dae) and as its ODE
 * (pend_ode) must give the same x_{k+1}, the same sensitivities and the same outputs
 * (the algebraic states eliminated exactly, to the Newton tolerance); the sensitivities
 * of a DAE with a nonlinear algebraic equation (cubic) match central differences of
 * the integrator; a DAE whose dg/dz is singular at Newton's start (sing) is reported
 * as a failed (not finite) call with the outputs untouched. Exits 1 on any failure. */
#include <math.h>
#include <stdio.h>

#include "cubic_integrator.h"
#include "pend_dae_integrator.h"
#include "pend_ode_integrator.h"
#include "sing_integrator.h"

static int failures = 0;

static void check(const char *what, double err, double tol)
{
  printf("%-52s %.3e (tol %.0e)%s\n", what, err, tol, err <= tol ? "" : "  FAIL");
  if (!(err <= tol)) ++failures;
}

static double max_rel(const double *a, const double *b, int n)
{
  double e = 0, s = 1;
  int i;
  for (i = 0; i < n; ++i) s = fmax(s, fabs(b[i]));
  for (i = 0; i < n; ++i) e = fmax(e, fabs(a[i] - b[i]));
  return e / s;
}

/* the pendulum: DAE against ODE, and the DAE's sensitivities against central
   differences of its integrator (cold starts, Newton converged) */
static void pendulum(void)
{
  const double x[4] = {0.1, 0.35, -0.2, 0.7}, u[1] = {2.5}, h = 1e-6;
  double xd[4], xo[4], Ad[16], Bd[4], Ao[16], Bo[4], Afd[16], Bfd[4], xp[4], xm[4], w[5];
  /* (the Jacobians' structural zeros are not written: zero them here) */
  double yd[2], yo[2], dyd[8] = {0}, dyo[8] = {0}, dydu_d[2] = {0}, dydu_o[2] = {0};
  static pend_dae_integrator wd;
  static pend_ode_integrator wo;
  int j, i, st;
  pend_dae_integrator_init(&wd);
  pend_ode_integrator_init(&wo);
  st = pend_dae_integrate_sens(&wd, x, u, 0, xd, Ad, Bd, 0);
  check("pend: DAE status", st, 0);
  st = pend_ode_integrate_sens(&wo, x, u, 0, xo, Ao, Bo, 0);
  check("pend: ODE status", st, 0);
  check("pend: x_next, DAE vs ODE (relative)", max_rel(xd, xo, 4), 1e-12);
  check("pend: A, DAE vs ODE", max_rel(Ad, Ao, 16), 1e-10);
  check("pend: B, DAE vs ODE", max_rel(Bd, Bo, 4), 1e-10);
  for (j = 0; j < 5; ++j) {
    for (i = 0; i < 4; ++i) w[i] = x[i];
    w[4] = u[0];
    w[j] += h;
    pend_dae_integrator_init(&wd);
    pend_dae_integrate(&wd, w, w + 4, 0, xp);
    w[j] -= 2 * h;
    pend_dae_integrator_init(&wd);
    pend_dae_integrate(&wd, w, w + 4, 0, xm);
    for (i = 0; i < 4; ++i) (j < 4 ? Afd + 4 * j : Bfd)[i] = (xp[i] - xm[i]) / (2 * h);
  }
  check("pend: A, DAE vs central differences", max_rel(Ad, Afd, 16), 1e-8);
  check("pend: B, DAE vs central differences", max_rel(Bd, Bfd, 4), 1e-8);
  /* an output of z: the accelerations, with their total Jacobians */
  pend_dae_acc_jac(x, u, 0, yd, dyd, dydu_d, 0);
  pend_ode_acc_jac(x, u, 0, yo, dyo, dydu_o, 0);
  check("pend: output [a, alpha], DAE vs ODE", max_rel(yd, yo, 2), 1e-13);
  check("pend: its d/dx, DAE vs ODE", max_rel(dyd, dyo, 8), 1e-12);
  check("pend: its d/du, DAE vs ODE", max_rel(dydu_d, dydu_o, 2), 1e-12);
}

/* a nonlinear algebraic equation with a parameter: A, B, P against central differences,
   the output z consistent (g = 0) with its derivative 1 / (3 z^2 + k) */
static void cubic(void)
{
  const double x[2] = {0.8, -0.3}, u[1] = {0.4}, p[1] = {0.7}, h = 1e-6;
  double xe[2], A[4], B[2], P[2], Afd[4], Bfd[2], Pfd[2], xp[2], xm[2], w[4];
  double z, dzdx[2] = {0}, dzdu[1] = {0}, dzdp[1] = {0};
  static cubic_integrator ws;
  int i, j;
  cubic_integrator_init(&ws);
  check("cubic: status", cubic_integrate_sens(&ws, x, u, p, xe, A, B, P), 0);
  for (j = 0; j < 4; ++j) {
    w[0] = x[0], w[1] = x[1], w[2] = u[0], w[3] = p[0];
    w[j] += h;
    cubic_integrator_init(&ws);
    cubic_integrate(&ws, w, w + 2, w + 3, xp);
    w[j] -= 2 * h;
    cubic_integrator_init(&ws);
    cubic_integrate(&ws, w, w + 2, w + 3, xm);
    for (i = 0; i < 2; ++i) (j < 2 ? Afd + 2 * j : j == 2 ? Bfd : Pfd)[i] = (xp[i] - xm[i]) / (2 * h);
  }
  check("cubic: A vs central differences", max_rel(A, Afd, 4), 1e-8);
  check("cubic: B vs central differences", max_rel(B, Bfd, 2), 1e-8);
  check("cubic: P vs central differences", max_rel(P, Pfd, 2), 1e-8);
  cubic_zed_jac(x, u, p, &z, dzdx, dzdu, dzdp);
  check("cubic: output z solves z^3 + k z = x", fabs(z * z * z + p[0] * z - x[0]), 1e-14);
  check("cubic: dz/dx = 1 / (3 z^2 + k)", fabs(dzdx[0] - 1 / (3 * z * z + p[0])), 1e-14);
  check("cubic: dz/dp = -z / (3 z^2 + k)", fabs(dzdp[0] + z / (3 * z * z + p[0])), 1e-14);
}

/* dg/dz singular at z = 0: the call fails as not finite, x_next untouched */
static void singular(void)
{
  const double x[1] = {0.5};
  double xe[1] = {-7}, A[1];
  static sing_integrator ws;
  sing_integrator_init(&ws);
  check("sing: status is SING_IRK_NOT_FINITE", sing_integrate_sens(&ws, x, 0, 0, xe, A, 0, 0) != SING_IRK_NOT_FINITE, 0);
  check("sing: x_next untouched", xe[0] != -7, 0);
}

int main(void)
{
  pendulum();
  cubic();
  singular();
  if (failures) printf("%d check(s) failed\n", failures);
  return failures != 0;
}
