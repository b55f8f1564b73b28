/* Small dense LU factorisation with partial pivoting (see linalg_lu.h). */
#include "linalg_lu.h"

#ifndef RTI_LINALG_LU_C
#define RTI_LINALG_LU_C

RTI_LINALG_API rti_int rti_lu_factor(rti_int n, rti_real *a, rti_int *piv)
{
    rti_int i, j, k, p;
    rti_real amax = 0, sum = 0, tol, t;
    for (i = 0; i < n * n; ++i) { /* branch-free, so it vectorises */
        t = rti_fabs(a[i]);
        sum += t;
        amax = rti_fmax(amax, t);
    }
    if (!rti_is_finite(sum)) /* NaN or Inf anywhere: not factorisable */
        return -1;
    tol = (rti_real)n * RTI_LU_EPS * amax;
    for (k = 0; k < n; ++k) {
        rti_real *ck = a + n * k;
        rti_real pmax = rti_fabs(ck[k]);
        p = k;
        for (i = k + 1; i < n; ++i) {
            t = rti_fabs(ck[i]);
            if (t > pmax) {
                pmax = t;
                p = i;
            }
        }
        piv[k] = p;
        if (!(pmax > tol) || !rti_is_finite(pmax))
            return k + 1;
        if (p != k) { /* swap rows k and p in every column */
            for (j = 0; j < n; ++j) {
                t = a[k + n * j];
                a[k + n * j] = a[p + n * j];
                a[p + n * j] = t;
            }
        }
        t = 1 / ck[k];
        for (i = k + 1; i < n; ++i)
            ck[i] *= t;
        for (j = k + 1; j < n; ++j) { /* rank-1 update of the trailing columns */
            rti_real *cj = a + n * j;
            const rti_real s = cj[k];
            if (s != 0)
                for (i = k + 1; i < n; ++i)
                    cj[i] -= s * ck[i];
        }
    }
    return 0;
}

RTI_LINALG_API void rti_lu_solve(rti_int n, const rti_real *lu, const rti_int *piv,
                                 rti_real *b, rti_int nrhs)
{
    rti_int i, k, c;
    for (c = 0; c < nrhs; ++c) {
        rti_real *x = b + n * c;
        for (k = 0; k < n; ++k) { /* the row swaps, in elimination order */
            const rti_real t = x[piv[k]];
            x[piv[k]] = x[k];
            x[k] = t;
        }
        for (k = 0; k < n; ++k) { /* L (unit diagonal) */
            const rti_real t = x[k];
            if (t != 0)
                for (i = k + 1; i < n; ++i)
                    x[i] -= t * lu[i + n * k];
        }
        for (k = n - 1; k >= 0; --k) { /* U */
            const rti_real t = (x[k] /= lu[k + n * k]);
            if (t != 0)
                for (i = 0; i < k; ++i)
                    x[i] -= t * lu[i + n * k];
        }
    }
}

RTI_LINALG_API void rti_lu_solve_rows(rti_int n, const rti_real *lu, const rti_int *piv,
                                      rti_real *b, rti_int nrhs)
{
    rti_int i, k, c;
    for (k = 0; k < n; ++k) /* the row swaps, in elimination order */
        if (piv[k] != k) {
            rti_real *bk = b + nrhs * k, *bp = b + nrhs * piv[k];
            for (c = 0; c < nrhs; ++c) {
                const rti_real t = bk[c];
                bk[c] = bp[c];
                bp[c] = t;
            }
        }
    for (k = 0; k < n; ++k) { /* L (unit diagonal) */
        const rti_real *bk = b + nrhs * k;
        for (i = k + 1; i < n; ++i) {
            const rti_real l = lu[i + n * k];
            if (l != 0) {
                rti_real *bi = b + nrhs * i;
                for (c = 0; c < nrhs; ++c)
                    bi[c] -= l * bk[c];
            }
        }
    }
    for (k = n - 1; k >= 0; --k) { /* U */
        rti_real *bk = b + nrhs * k;
        const rti_real d = 1 / lu[k + n * k];
        for (c = 0; c < nrhs; ++c)
            bk[c] *= d;
        for (i = 0; i < k; ++i) {
            const rti_real u = lu[i + n * k];
            if (u != 0) {
                rti_real *bi = b + nrhs * i;
                for (c = 0; c < nrhs; ++c)
                    bi[c] -= u * bk[c];
            }
        }
    }
}

#endif
