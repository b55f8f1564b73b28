/* A closed loop of a generated NMPC with a rate bound (rates.rti, pend_rate_bound or
 * pend_rate_both, built with SOLVER, SOLVER_UC, RATE_LO, RATE_HI): 50 samples of
 * prepare, feedback, shift on the pendulum plant (its equations integrated here with
 * RK4, 20 steps per sample), from the pendulum leaning 0.35 rad and u_{-1} = 1.5.
 * Asserts at every sample that u_{-1} (get_previous_control) is the control applied at
 * the sample before, and that the applied control's rate stays within the bound (to
 * 1e-7); that the bound was reached; that at sample 20, where the plant applies
 * another control than feedback's (an actuator that lags by 1 N) and
 * set_previous_control says so, the next rate is against that control; and that the
 * pendulum is back within 0.1 rad of upright at the end. Exit status 0: all held. */
#include <math.h>
#include <stdio.h>

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define STR2(a) #a
#define STR(a) STR2(a)
#define API(name) CAT(SOLVER, CAT(_, name))
#define DIM(name) CAT(SOLVER_UC, CAT(_, name))
#include STR(SOLVER.h)

#define SAMPLES 50
#define DT (1.0 / DIM(N)) /* the solver's interval */
#define TOL 1e-7

static API(solver) s;

static void rhs(const double *x, double F, double *dx)
{
  const double M = 1.0, m = 0.1, l = 0.8, g = 9.81;
  const double sn = sin(x[1]), c = cos(x[1]), den = M + m - m * c * c;
  dx[0] = x[2];
  dx[1] = x[3];
  dx[2] = (-m * l * sn * x[3] * x[3] + m * g * c * sn + F) / den;
  dx[3] = (-m * l * c * sn * x[3] * x[3] + F * c + (M + m) * g * sn) / (l * den);
}

static void plant(double *x, double F)
{
  double k1[4], k2[4], k3[4], k4[4], t[4];
  const double h = DT / 20;
  int n, i;
  for (n = 0; n < 20; ++n) {
    rhs(x, F, k1);
    for (i = 0; i < 4; ++i) t[i] = x[i] + h / 2 * k1[i];
    rhs(t, F, k2);
    for (i = 0; i < 4; ++i) t[i] = x[i] + h / 2 * k2[i];
    rhs(t, F, k3);
    for (i = 0; i < 4; ++i) t[i] = x[i] + h * k3[i];
    rhs(t, F, k4);
    for (i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

int main(void)
{
  double x[4] = {0, 0.35, 0, 0}, u0[1], applied = 1.5, closest = 1e300;
  int n, fails = 0;
  API(init)(&s);
  API(set_state_guess)(&s, -1, x);
  if (API(set_previous_control)(&s, &applied) != 0) return 1;
  for (n = 0; n < SAMPLES; ++n) {
    const double prev = API(get_previous_control)(&s)[0];
    int st = API(prepare)(&s), sf;
    double rate;
    if (fabs(prev - applied) > 1e-15) {
      printf("FAIL sample %d: u_{-1} = %.17g, applied before %.17g\n", n, prev, applied);
      ++fails;
    }
    sf = API(feedback)(&s, x, u0);
    rate = u0[0] - applied;
    if (st != 0 || sf != 0 || rate < RATE_LO - TOL || rate > RATE_HI + TOL) {
      printf("FAIL sample %d: prepare %d, feedback %d, rate %.12g outside [%g, %g]\n", n, st, sf,
             rate, RATE_LO, RATE_HI);
      ++fails;
    }
    closest = fmin(closest, fmin(fabs(rate - RATE_LO), fabs(rate - RATE_HI)));
    applied = u0[0];
    if (n == 20) { /* the actuator lags: the plant gets 1 N less, and the solver is told */
      applied = u0[0] - 1;
      API(set_previous_control)(&s, &applied);
    }
    printf("sample %2d: theta %+.4f, F %+.6f, rate %+.6f\n", n, x[1], u0[0], rate);
    plant(x, applied);
    API(shift)(&s);
    if (n != 20 && API(get_previous_control)(&s)[0] != u0[0]) {
      printf("FAIL sample %d: after shift u_{-1} = %.17g, not feedback's %.17g\n", n,
             API(get_previous_control)(&s)[0], u0[0]);
      ++fails;
    }
  }
  if (closest > 1e-8) {
    printf("FAIL the rate bound was never reached (closest %.3e)\n", closest);
    ++fails;
  }
  if (fabs(x[1]) > 0.1) {
    printf("FAIL theta %.4f at the end: not upright\n", x[1]);
    ++fails;
  }
  printf("%s: %d samples, rate bound reached to %.2e, %d failure(s)\n", STR(SOLVER), SAMPLES,
         closest, fails);
  return fails != 0;
}
