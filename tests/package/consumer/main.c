/* The outside project's program: the solver from rtigen_add_solver, its header found
   through the target's usage requirements, in a short closed loop (exact Euler plant). */
#include <math.h>
#include <stdio.h>

#include "mass_nmpc.h"

static mass_nmpc_solver s;

int main(void)
{
  mass_nmpc_real x[2] = {1.0, 0.0}, u[1];
  int k, st;
  if (MASS_NMPC_NH != 1 || MASS_NMPC_H_SPEED != 0) return 3; /* the named bound's row */
#ifdef CONSUMER_SINGLE
  if (sizeof(mass_nmpc_real) != sizeof(float)) return 4;
  if (MASS_NMPC_THREADS_MAX != 2) return 5; /* OPENMP: the generator's default */
#else
  if (MASS_NMPC_THREADS_MAX != 1) return 5; /* serial: rtigen_add_solver's --threads-max 1 */
#endif
  mass_nmpc_init(&s);
  for (k = 0; k < 40; ++k) {
    mass_nmpc_prepare(&s);
    st = mass_nmpc_feedback(&s, x, u);
    if (st != MASS_NMPC_SOLVED || !(fabs(u[0]) <= 1.0 + 1e-9)) {
      printf("sample %d: status %s, u0 %g\n", k, mass_nmpc_status_string(st), (double)u[0]);
      return 1;
    }
    x[0] += 0.1 * x[1] + 0.005 * u[0];
    x[1] += 0.1 * u[0];
    mass_nmpc_shift(&s);
  }
  printf("p %g v %g\n", (double)x[0], (double)x[1]);
  return fabs(x[0]) < 0.05 && fabs(x[1]) < 0.05 ? 0 : 2; /* brought to the origin */
}
