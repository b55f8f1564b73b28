/* Input checks and KKT residuals shared by the dense QP solvers (see qp_common.h). */
#include "qp_common.h"

/* A sum of v - v (0 for a finite v, NaN for Inf or NaN) in eight independent lanes
 * without a branch per entry, so that the loop vectorises: H and A are checked at every
 * factorisation. */
rti_int rti_qp_check_finite(rti_int k, const rti_real *v)
{
    rti_int i, j;
    rti_real acc[8] = {0, 0, 0, 0, 0, 0, 0, 0}, a = 0;
    for (i = 0; i + 8 <= k; i += 8) {
        for (j = 0; j < 8; ++j) {
            acc[j] += v[i + j] - v[i + j];
        }
    }
    for (; i < k; ++i) {
        a += v[i] - v[i];
    }
    for (j = 0; j < 8; ++j) {
        a += acc[j];
    }
    return a == 0 ? RTI_QP_SOLVED : RTI_QP_BAD_INPUT;
}

rti_int rti_qp_check_finite_lower(rti_int n, const rti_real *H)
{
    rti_int i;
    for (i = 0; i < n; ++i) {
        if (rti_qp_check_finite(i + 1, H + i * n) != RTI_QP_SOLVED) {
            return RTI_QP_BAD_INPUT;
        }
    }
    return RTI_QP_SOLVED;
}

static rti_int rti_qp_check_bounds(rti_int k, const rti_real *lo, const rti_real *hi)
{
    rti_int i;
    for (i = 0; i < k; ++i) {
        /* NaN fails every comparison: x != x */
        if (lo[i] != lo[i] || hi[i] != hi[i]) {
            return RTI_QP_BAD_INPUT;
        }
        if (lo[i] >= RTI_INF || hi[i] <= -RTI_INF) {
            return RTI_QP_BAD_INPUT;
        }
    }
    return RTI_QP_SOLVED;
}

rti_int rti_qp_check_vectors(rti_int n, rti_int m, const rti_real *g,
                             const rti_real *lb, const rti_real *ub,
                             const rti_real *lbA, const rti_real *ubA)
{
    if (n < 0 || m < 0) {
        return RTI_QP_BAD_INPUT;
    }
    if (rti_qp_check_finite(n, g) != RTI_QP_SOLVED) {
        return RTI_QP_BAD_INPUT;
    }
    if (rti_qp_check_bounds(n, lb, ub) != RTI_QP_SOLVED) {
        return RTI_QP_BAD_INPUT;
    }
    if (rti_qp_check_bounds(m, lbA, ubA) != RTI_QP_SOLVED) {
        return RTI_QP_BAD_INPUT;
    }
    return RTI_QP_SOLVED;
}

/* violation and complementarity of one two-sided constraint with value v, multiplier l */
static void rti_qp_kkt_one(rti_real v, rti_real lo, rti_real hi, rti_real l,
                           rti_real *prim, rti_real *comp)
{
    rti_real e;
    if (lo > -RTI_INF && lo - v > *prim) {
        *prim = lo - v;
    }
    if (hi < RTI_INF && v - hi > *prim) {
        *prim = v - hi;
    }
    if (l > 0) {
        e = hi < RTI_INF ? l * rti_fabs(hi - v) : l;
    } else if (l < 0) {
        e = lo > -RTI_INF ? -l * rti_fabs(v - lo) : -l;
    } else {
        e = 0;
    }
    if (e > *comp) {
        *comp = e;
    }
}

void rti_qp_kkt_residuals(rti_int n, rti_int m, const rti_real *H, const rti_real *g,
                          const rti_real *A, const rti_real *lb, const rti_real *ub,
                          const rti_real *lbA, const rti_real *ubA, const rti_real *z,
                          const rti_real *lam, rti_real *work, rti_qp_kkt *kkt)
{
    rti_int i, j;
    rti_real s, obj, prim, comp, dual;
    rti_real *r = work;      /* n: H z + g + lam_b + A' lam_A */
    rti_real *az = work + n; /* m: A z */
    obj = 0;
    for (i = 0; i < n; ++i) {
        s = 0;
        for (j = 0; j <= i; ++j) { /* H's lower triangle only (qp_common.h) */
            s += H[i * n + j] * z[j];
        }
        for (; j < n; ++j) {
            s += H[j * n + i] * z[j];
        }
        obj += z[i] * (0.5 * s + g[i]);
        r[i] = s + g[i] + lam[i];
    }
    for (i = 0; i < m; ++i) {
        s = 0;
        for (j = 0; j < n; ++j) {
            s += A[i * n + j] * z[j];
            r[j] += A[i * n + j] * lam[n + i];
        }
        az[i] = s;
    }
    prim = 0;
    comp = 0;
    dual = 0;
    for (i = 0; i < n; ++i) {
        if (rti_fabs(r[i]) > dual) {
            dual = rti_fabs(r[i]);
        }
        rti_qp_kkt_one(z[i], lb[i], ub[i], lam[i], &prim, &comp);
    }
    for (i = 0; i < m; ++i) {
        rti_qp_kkt_one(az[i], lbA[i], ubA[i], lam[n + i], &prim, &comp);
    }
    kkt->primal = prim;
    kkt->dual = dual;
    kkt->comp = comp;
    kkt->objective = obj;
}
