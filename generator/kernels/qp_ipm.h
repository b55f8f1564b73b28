/* Dense primal-dual interior-point QP solver (Mehrotra predictor-corrector), the
 * fallback of the dual active-set solver (qp_dense.h) for the problem of qp_common.h.
 * Inequalities (finite sides of bounds and rows) get slacks; equalities (lo = hi) are
 * kept as equations and eliminated through a Schur complement. Each iteration factors
 * M = H + rho I + C' (Lambda / S) C by Cholesky: O(n^3 + m n^2). H may be positive
 * semidefinite (rho regularises). Needs no factor call, keeps no warm start.
 *   rti_real buf[RTI_QP_IPM_WORKSPACE_REALS(N, M)]; rti_qp_ipm_workspace w;
 *   rti_qp_ipm_init(&w, N, M, buf); status = rti_qp_ipm_solve(&w, H, g, A, lb, ub, lbA, ubA);
 * The number of equalities must not exceed n. */
#ifndef RTI_QP_IPM_H
#define RTI_QP_IPM_H

#include "rti_types.h"
#include "qp_common.h"

#define RTI_QP_IPM_WORKSPACE_REALS(n, m) (3 * (n) * (n) + 6 * (n) + 14 * ((n) + (m)) + 4)

typedef struct {
    rti_int max_iter; /* interior-point iterations */
    rti_real tol;     /* relative KKT tolerance */
    rti_real reg;     /* primal regularisation rho, relative to max(1, max H_ii) */
} rti_qp_ipm_settings;

typedef struct {
    rti_int n, m;
    rti_qp_ipm_settings settings;
    rti_real *z;   /* n: primal solution */
    rti_real *lam; /* n + m: multipliers (signs as in qp_common.h) */
    rti_int iter;  /* iterations of the last solve */
    rti_real *M, *W, *S, *slo, *shi, *llo, *lhi, *y;
    rti_real *dslo, *dshi, *dllo, *dlhi, *dy, *cz, *rd, *dz, *r1, *t1, *t2, *dz2;
} rti_qp_ipm_workspace;

rti_int rti_qp_ipm_init(rti_qp_ipm_workspace *w, rti_int n, rti_int m, rti_real *rbuf);

rti_int rti_qp_ipm_solve(rti_qp_ipm_workspace *w, const rti_real *H, const rti_real *g,
                         const rti_real *A, const rti_real *lb, const rti_real *ub,
                         const rti_real *lbA, const rti_real *ubA);

#endif
