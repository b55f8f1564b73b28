/* The Hessian clipping of the general cost terms (ocp_costs.c's rti_cost_project, inside
 * a generated unit: this file includes pend_clipped.c to reach the static function) on
 * symmetric matrices of known eigendecomposition A = Q diag(d) Q', Q a Householder
 * reflector: the result must be Q diag(max(d, MIN_EIG)) Q' to rounding. */
#include <math.h>
#include <stdio.h>

#include "pend_clipped.c"

#define MIN_EIG PEND_CLIPPED_COST_MIN_EIG

static int failures = 0;

/* Q diag(d) Q' (n x n, column-major) with Q = I - 2 v v' / v'v. */
static void compose(int n, const double *v, const double *d, double *A)
{
  double Q[9], vv = 0;
  int i, j, k;
  for (i = 0; i < n; ++i) vv += v[i] * v[i];
  for (j = 0; j < n; ++j)
    for (i = 0; i < n; ++i) Q[i + n * j] = (i == j) - 2 * v[i] * v[j] / vv;
  for (j = 0; j < n; ++j)
    for (i = 0; i < n; ++i) {
      double acc = 0;
      for (k = 0; k < n; ++k) acc += Q[i + n * k] * d[k] * Q[j + n * k];
      A[i + n * j] = acc;
    }
}

static void check(const char *what, int n, const double *v, const double *d)
{
  double A[9], want[9], dc[3], err = 0;
  int i;
  for (i = 0; i < n; ++i) dc[i] = d[i] > MIN_EIG ? d[i] : MIN_EIG;
  compose(n, v, d, A);
  compose(n, v, dc, want);
  pend_clipped_cost_project(n, A);
  for (i = 0; i < n * n; ++i)
    if (fabs(A[i] - want[i]) > err) err = fabs(A[i] - want[i]);
  printf("%-4s %-44s max error %.2e\n", err <= 1e-13 ? "ok" : "FAIL", what, err);
  if (!(err <= 1e-13)) ++failures;
}

int main(void)
{
  static const double v3[3] = {1, 2, 3}, v2[2] = {1, -1}, e1[3] = {1, 0, 0};
  static const double indef[3] = {2, -1, 0.5}, pd[3] = {3, 1, 0.25}, zero[3] = {0, 0, 0};
  static const double neg[3] = {-4, -1e-3, -2}, pair[2] = {3, -1}, diagonal[3] = {-1, 2, 0};
  check("3 x 3 indefinite: one eigenvalue clipped", 3, v3, indef);
  check("3 x 3 positive definite: unchanged", 3, v3, pd);
  check("3 x 3 negative definite: MIN_EIG I", 3, v3, neg);
  check("3 x 3 zero: MIN_EIG I", 3, v3, zero);
  check("3 x 3 diagonal (no rotation)", 3, e1, diagonal);
  check("2 x 2 [[1, 2], [2, 1]]", 2, v2, pair);
  printf("MIN_EIG %g\n", (double)MIN_EIG);
  return failures ? 1 : 0;
}
