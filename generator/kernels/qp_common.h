/* Dense convex QP: problem statement, status codes and helpers shared by the dense
 * dual active-set solver (qp_dense.h) and the interior-point fallback (qp_ipm.h).
 *
 *   minimise    1/2 z' H z + g' z
 *   subject to  lb  <= z   <= ub      (simple bounds; <= -RTI_INF / >= RTI_INF: none)
 *               lbA <= A z <= ubA     (A dense m x n, row-major; lbA = ubA: equality)
 *
 * H is n x n and symmetric; only its lower triangle, row-major (H[i*n + j] for j <= i,
 * the upper triangle of a column-major matrix), is read or checked, so the other half
 * may hold anything (the OCP solvers' condensing writes one half). Multipliers follow
 * H z + g + lam_b + A' lam_A = 0 with lam > 0 where an upper bound is active and
 * lam < 0 where a lower bound is active (lam = [lam_b (n); lam_A (m)]). */
#ifndef RTI_QP_COMMON_H
#define RTI_QP_COMMON_H

#include "rti_types.h"

/* Status of every QP call. */
typedef enum {
    RTI_QP_SOLVED = 0,            /* KKT conditions hold to the tolerances */
    RTI_QP_MAX_ITER = 1,          /* iteration cap reached; z is the last iterate */
    RTI_QP_PRIMAL_INFEASIBLE = 2, /* the constraints admit no point */
    RTI_QP_DUAL_INFEASIBLE = 3,   /* unbounded below (nonconvex or ray of descent) */
    RTI_QP_NOT_POSDEF = 4,        /* H (+ regularisation) not positive definite */
    RTI_QP_BAD_INPUT = 5,         /* NaN/Inf in data, lb > ub of NaN kind, bad sizes */
    RTI_QP_NOT_FACTORED = 6,      /* solve called without a successful factor */
    RTI_QP_NUMERICAL = 7,         /* numerical breakdown (loss of accuracy) */
    RTI_QP_STATUS_COUNT
} rti_qp_status;

/* Which method produced the answer of the last solve. */
typedef enum {
    RTI_QP_SOLVER_NONE = 0,
    RTI_QP_SOLVER_ACTIVE_SET = 1, /* dual active set on H */
    RTI_QP_SOLVER_PROXIMAL = 2,   /* dual active set, proximal outer loop (H psd) */
    RTI_QP_SOLVER_IPM = 3         /* dense primal-dual interior point */
} rti_qp_solver_id;

/* KKT residuals of (z, lam), infinity norms. */
typedef struct {
    rti_real primal;  /* largest bound / row violation */
    rti_real dual;    /* || H z + g + lam_b + A' lam_A || */
    rti_real comp;    /* largest |lam_i| * distance of constraint i to its active side,
                         and wrong-signed multipliers */
    rti_real objective; /* 1/2 z'Hz + g'z */
} rti_qp_kkt;

/* RTI_QP_SOLVED if g, bounds are free of NaN, lower bounds are not +Inf and upper
 * bounds not -Inf; RTI_QP_BAD_INPUT otherwise. Pointers may be 0 when the size is 0. */
rti_int rti_qp_check_vectors(rti_int n, rti_int m, const rti_real *g,
                             const rti_real *lb, const rti_real *ub,
                             const rti_real *lbA, const rti_real *ubA);

/* RTI_QP_SOLVED if every entry of the k values is finite. */
rti_int rti_qp_check_finite(rti_int k, const rti_real *v);
/* The same for the lower triangle (row-major) of the n x n matrix H, the part read. */
rti_int rti_qp_check_finite_lower(rti_int n, const rti_real *H);

/* KKT residuals; work has n + m reals. */
void rti_qp_kkt_residuals(rti_int n, rti_int m, const rti_real *H, const rti_real *g,
                          const rti_real *A, const rti_real *lb, const rti_real *ub,
                          const rti_real *lbA, const rti_real *ubA, const rti_real *z,
                          const rti_real *lam, rti_real *work, rti_qp_kkt *kkt);

#endif
