/* The benchmark loop of bench_powertrain.py: SAMPLES real-time iterations of one
 * generated powertrain NMPC (SOLVER, SOLVERU: its prefix in lower and upper case;
 * HAS_INTEGER: it has the convexified gear, rounded after every feedback), each sample's
 * initial state the plan's prediction one interval ahead (a closed loop on the model),
 * from 15 m/s towards 25 m/s, the speed limit open. C89, no heap. */
#include <stdio.h>
#include SOLVER_HEADER
#include SOLVER_INTERNAL /* the solver struct, for static storage */

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define F(name) CAT(SOLVER, name)
#define C(name) CAT(SOLVERU, name)

static F(_solver) solver;

int main(void)
{
  F(_real) x0[C(_NX)], u0[C(_NU)], p[1];
  const F(_real) *x1;
  int k, i;
#if HAS_INTEGER
  F(_rounding) r;
  F(_int) gear = 0;
  F(_real) gap = 0;
  F(_rounding_init)(&r);
#endif
  if (F(_init)(&solver) != C(_SOLVED)) return 1;
  p[0] = 40;
  F(_set_params)(&solver, -1, p);
  x0[0] = 15;
  for (i = 1; i < C(_NX); ++i) x0[i] = 0;
  F(_set_state_guess)(&solver, -1, x0);
  for (k = 0; k < SAMPLES; ++k) {
    F(_prepare)(&solver);
    if (F(_feedback)(&solver, x0, u0) > C(_QP_ITERATION_LIMIT)) return 2;
#if HAS_INTEGER
    if (F(_round_integer)(&solver, &r, &gear, &gap) != C(_SOLVED)) return 3;
#endif
    x1 = F(_get_state)(&solver, 1);
    for (i = 0; i < C(_NX); ++i) x0[i] = x1[i];
    F(_shift)(&solver);
  }
  printf("v %g\n", (double)x0[0]);
  return 0;
}
