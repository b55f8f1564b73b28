/* The cost terms beyond least squares (`minimize [terminal] [linear] E`, laid out by
 * emit/solver_costs.cpp): at each stage their exact gradient joins q_k, r_k (at node N,
 * q_N), which the condensing carries through the state sensitivities as it carries the
 * least squares' gradient; the general terms' exact Hessian over the variables it
 * touches (the support, RTI_NCS of [x; u], RTI_NCSN of x_N), its eigenvalues raised to
 * at least RTI_COST_MIN_EIG, joins the Gauss-Newton blocks Q_k, S_k, R_k (Q_N). The
 * gradient being exact, a converged iteration is a KKT point of the problem itself; the
 * Hessian being approximate, the rate is linear. Template: pasted before ocp_condense.c,
 * after the generated rti_stage_cost, rti_term_cost and the RTI_NCS.. tables. */

/* About the square root of the precision's epsilon: small enough to leave a convex
 * term's curvature as it is, large enough to keep the blocks positive definite in the
 * directions a term's Hessian is singular or negative in. */
#define RTI_COST_MIN_EIG (RTI_EPS > 1e-10 ? 3.5e-4 : 1.5e-8)
#define RTI_COST_SWEEPS 30 /* Jacobi sweeps at most (a few suffice: quadratic convergence) */
#define RTI_NCMAX (RTI_NCS > RTI_NCSN ? (RTI_NCS > 0 ? RTI_NCS : 1) : RTI_NCSN)

#if RTI_NCS > 0 || RTI_NCSN > 0
/* A (n x n, symmetric, column-major) replaced by V max(D, RTI_COST_MIN_EIG) V' from its
 * eigendecomposition A = V D V' by cyclic Jacobi rotations (each zeroes one off-diagonal
 * pair; the sweeps stop when none is left above the precision against its diagonal). */
static void rti_cost_project(rti_int n, rti_real *A)
{
  rti_real V[RTI_NCMAX * RTI_NCMAX], d[RTI_NCMAX];
  rti_int i, j, k, sweep, rotated = 1;
  for (i = 0; i < n * n; ++i) V[i] = 0;
  for (i = 0; i < n; ++i) V[i + n * i] = 1;
  for (sweep = 0; sweep < RTI_COST_SWEEPS && rotated; ++sweep) {
    rotated = 0;
    for (i = 0; i < n; ++i)
      for (j = i + 1; j < n; ++j) {
        rti_real apq = A[i + n * j], app = A[i + n * i], aqq = A[j + n * j], th, t, c, sn;
        if (rti_fabs(apq) <= RTI_EPS * RTI_EPS * (rti_fabs(app) + rti_fabs(aqq)) ||
            apq == 0)
          continue;
        rotated = 1;
        th = (aqq - app) / (2 * apq);
        t = rti_fabs(th) > 1e15 ? 1 / (2 * th) : (th >= 0 ? 1 : -1) / (rti_fabs(th) + sqrt(th * th + 1));
        c = 1 / sqrt(t * t + 1);
        sn = t * c;
        for (k = 0; k < n; ++k) { /* A J: columns i, j */
          rti_real a = A[k + n * i], b = A[k + n * j];
          A[k + n * i] = c * a - sn * b;
          A[k + n * j] = sn * a + c * b;
        }
        for (k = 0; k < n; ++k) { /* J' (A J): rows i, j */
          rti_real a = A[i + n * k], b = A[j + n * k];
          A[i + n * k] = c * a - sn * b;
          A[j + n * k] = sn * a + c * b;
        }
        for (k = 0; k < n; ++k) { /* V J */
          rti_real a = V[k + n * i], b = V[k + n * j];
          V[k + n * i] = c * a - sn * b;
          V[k + n * j] = sn * a + c * b;
        }
        A[i + n * j] = A[j + n * i] = 0; /* what the rotation made of them, but rounding */
      }
  }
  for (i = 0; i < n; ++i) d[i] = rti_fmax(A[i + n * i], RTI_COST_MIN_EIG);
  for (j = 0; j < n; ++j)
    for (i = 0; i <= j; ++i) {
      rti_real acc = 0;
      for (k = 0; k < n; ++k) acc += V[i + n * k] * d[k] * V[j + n * k];
      A[i + n * j] = A[j + n * i] = acc;
    }
}
#endif

#if RTI_STAGE_COST
/* Stage k's cost terms at (x, u, p) into its q, r and (general terms) Q, S, R. */
static void rti_add_stage_cost(const rti_real *x, const rti_real *u, const rti_real *p,
                               rti_real *q, rti_real *r, rti_real *Q, rti_real *S, rti_real *R)
{
  rti_int i;
  rti_real g[RTI_NX + RTI_NU];
#if RTI_NCS > 0
  rti_int j;
  rti_real H[RTI_NCS * RTI_NCS];
  rti_stage_cost(x, u, p, g, H);
  rti_cost_project(RTI_NCS, H);
  for (j = 0; j < RTI_NCS; ++j)
    for (i = 0; i < RTI_NCS; ++i) {
      const rti_int a = rti_cost_support[i], b = rti_cost_support[j];
      const rti_real h = H[i + RTI_NCS * j];
      if (a < RTI_NX && b < RTI_NX) Q[a + RTI_NX * b] += h;
      else if (a < RTI_NX) S[a + RTI_NX * (b - RTI_NX)] += h;
      else if (b >= RTI_NX) R[(a - RTI_NX) + RTI_NU * (b - RTI_NX)] += h;
      /* (a in u, b in x): the transpose of an S entry, which S holds */
    }
#else
  rti_stage_cost(x, u, p, g);
  (void)Q;
  (void)S;
  (void)R;
#endif
  for (i = 0; i < RTI_NX; ++i) q[i] += g[i];
  for (i = 0; i < RTI_NU; ++i) r[i] += g[RTI_NX + i];
}
#else
#define rti_add_stage_cost(x, u, p, q, r, Q, S, R) ((void)0)
#endif

#if RTI_TERM_COST
/* The terminal cost terms at (x_N, p_N) into q_N and (general terms) Q_N. */
static void rti_add_term_cost(const rti_real *x, const rti_real *p, rti_real *q, rti_real *Q)
{
  rti_int i;
  rti_real g[RTI_NX];
#if RTI_NCSN > 0
  rti_int j;
  rti_real H[RTI_NCSN * RTI_NCSN];
  rti_term_cost(x, p, g, H);
  rti_cost_project(RTI_NCSN, H);
  for (j = 0; j < RTI_NCSN; ++j)
    for (i = 0; i < RTI_NCSN; ++i)
      Q[rti_cost_supportN[i] + RTI_NX * rti_cost_supportN[j]] += H[i + RTI_NCSN * j];
#else
  rti_term_cost(x, p, g);
  (void)Q;
#endif
  for (i = 0; i < RTI_NX; ++i) q[i] += g[i];
}
#else
#define rti_add_term_cost(x, p, q, Q) ((void)0)
#endif
