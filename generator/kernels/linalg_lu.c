/* Small dense LU factorisation with partial pivoting (see linalg_lu.h). */
#include "linalg_lu.h"

#ifndef RTI_LINALG_LU_C
#define RTI_LINALG_LU_C

RTI_LINALG_API rti_int rti_lu_factor(rti_int n, rti_real *a, rti_int *piv)
{
    rti_int i, j, k, p, j0, nb, nq;
    rti_real amax, sum, tol, t, sl[4] = {0, 0, 0, 0}, ml[4] = {0, 0, 0, 0};
    /* the sum and the largest of |a_ij| in four independent lanes, branch-free, so
       that the loop vectorises (one lane would be a chain of dependent additions);
       the n*n % 4 first entries go to lane 0 */
    nq = n * n / 4;
    for (i = 0; i < n * n - 4 * nq; ++i) {
        t = rti_fabs(a[i]);
        sl[0] += t;
        ml[0] = rti_fmax(ml[0], t);
    }
    for (k = 0; k < nq; ++k)
        for (j = 0; j < 4; ++j) {
            t = rti_fabs(a[i + 4 * k + j]);
            sl[j] += t;
            ml[j] = rti_fmax(ml[j], t);
        }
    sum = (sl[0] + sl[1]) + (sl[2] + sl[3]);
    amax = rti_fmax(rti_fmax(ml[0], ml[1]), rti_fmax(ml[2], ml[3]));
    if (!rti_is_finite(sum)) /* NaN or Inf anywhere: not factorisable */
        return -1;
    tol = (rti_real)n * RTI_LU_EPS * amax;
    /* Panels of four columns. Inside a panel each column first takes the updates of
     * the panel's earlier columns (in their order), then its pivot is chosen and its
     * row swap applied to every column; the columns after the panel then take the
     * panel's four updates in one pass, ((a - l0 u0) - l1 u1) - l2 u2) - l3 u3, the
     * roundings of the column-at-a-time elimination with a quarter of its passes over
     * the trailing matrix. */
    for (j0 = 0; j0 < n; j0 += nb) {
        /* below 8 columns the panels' bookkeeping costs more than it saves: one column
           at a time (the same arithmetic) */
        nb = n < 8 ? 1 : n - j0 < 4 ? n - j0 : 4;
        for (k = j0; k < j0 + nb; ++k) {
            rti_real *ck = a + n * k;
            rti_real pmax;
            for (j = j0; j < k; ++j) { /* updates of the panel's earlier columns */
                const rti_real *cj = a + n * j;
                const rti_real s = ck[j];
                if (s != 0)
                    for (i = j + 1; i < n; ++i)
                        ck[i] -= s * cj[i];
            }
            pmax = rti_fabs(ck[k]);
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
        }
        if (nb == 1) { /* a rank-1 update of the later columns */
            const rti_real *ck = a + n * j0;
            for (j = j0 + 1; j < n; ++j) {
                rti_real *cj = a + n * j;
                const rti_real s = cj[j0];
                if (s != 0)
                    for (i = j0 + 1; i < n; ++i)
                        cj[i] -= s * ck[i];
            }
            continue;
        }
        /* the later columns (only after a full panel: a shorter one is the last) */
        for (j = j0 + nb; j < n; ++j) {
            rti_real *cj = a + n * j;
            const rti_real *l0 = a + n * j0, *l1 = l0 + n, *l2 = l1 + n, *l3 = l2 + n;
            rti_real u0, u1, u2, u3;
            /* the panel's rows of the column: a unit lower triangular solve */
            u0 = cj[j0];
            u1 = cj[j0 + 1] -= u0 * l0[j0 + 1];
            cj[j0 + 2] -= u0 * l0[j0 + 2];
            u2 = cj[j0 + 2] -= u1 * l1[j0 + 2];
            cj[j0 + 3] -= u0 * l0[j0 + 3];
            cj[j0 + 3] -= u1 * l1[j0 + 3];
            u3 = cj[j0 + 3] -= u2 * l2[j0 + 3];
            if (u0 == 0 && u1 == 0 && u2 == 0 && u3 == 0)
                continue;
            for (i = j0 + 4; i < n; ++i)
                cj[i] = cj[i] - u0 * l0[i] - u1 * l1[i] - u2 * l2[i] - u3 * l3[i];
        }
    }
    return 0;
}

#ifndef RTI_LU_OMIT_SOLVE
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

#endif

/* b_i -= m * b_k along a row of nrhs entries */
static void rti_lu_row_axpy(rti_real *bi, rti_real m, const rti_real *bk, rti_int nrhs)
{
    rti_int c;
    if (m != 0)
        for (c = 0; c < nrhs; ++c)
            bi[c] -= m * bk[c];
}

/* The updates of four rows at once: b_i = (((b_i - m0 b0) - m1 b1) - m2 b2) - m3 b3, the
 * roundings of the four single updates in that order with one pass over b_i. */
static void rti_lu_row_axpy4(rti_real *bi, const rti_real *m, const rti_real *b0,
                             const rti_real *b1, const rti_real *b2, const rti_real *b3,
                             rti_int nrhs)
{
    rti_int c;
    if (m[0] == 0 && m[1] == 0 && m[2] == 0 && m[3] == 0)
        return;
    for (c = 0; c < nrhs; ++c)
        bi[c] = bi[c] - m[0] * b0[c] - m[1] * b1[c] - m[2] * b2[c] - m[3] * b3[c];
}

RTI_LINALG_API void rti_lu_solve_rows(rti_int n, const rti_real *lu, const rti_int *piv,
                                      rti_real *b, rti_int nrhs)
{
    rti_int i, k, c, j, n4, k0;
    rti_real m[4];
    for (k = 0; k < n; ++k) /* the row swaps, in elimination order */
        if (piv[k] != k) {
            rti_real *bk = b + nrhs * k, *bp = b + nrhs * piv[k];
            for (c = 0; c < nrhs; ++c) {
                const rti_real t = bk[c];
                bk[c] = bp[c];
                bp[c] = t;
            }
        }
    /* L (unit diagonal), four columns at a time: the four rows first among themselves,
     * then every later row takes their four updates in one pass */
    n4 = n - n % 4;
    for (k = 0; k < n4; k += 4) {
        rti_real *b0 = b + nrhs * k, *b1 = b0 + nrhs, *b2 = b1 + nrhs, *b3 = b2 + nrhs;
        rti_lu_row_axpy(b1, lu[k + 1 + n * k], b0, nrhs);
        rti_lu_row_axpy(b2, lu[k + 2 + n * k], b0, nrhs);
        rti_lu_row_axpy(b2, lu[k + 2 + n * (k + 1)], b1, nrhs);
        rti_lu_row_axpy(b3, lu[k + 3 + n * k], b0, nrhs);
        rti_lu_row_axpy(b3, lu[k + 3 + n * (k + 1)], b1, nrhs);
        rti_lu_row_axpy(b3, lu[k + 3 + n * (k + 2)], b2, nrhs);
        for (i = k + 4; i < n; ++i) {
            for (j = 0; j < 4; ++j)
                m[j] = lu[i + n * (k + j)];
            rti_lu_row_axpy4(b + nrhs * i, m, b0, b1, b2, b3, nrhs);
        }
    }
    for (k = n4; k < n; ++k)
        for (i = k + 1; i < n; ++i)
            rti_lu_row_axpy(b + nrhs * i, lu[i + n * k], b + nrhs * k, nrhs);
    /* U, from the last row up, four at a time in the same way: rows k0 + 3 .. k0 */
    for (k0 = n - 4; k0 >= 0; k0 -= 4) {
        rti_real *b0 = b + nrhs * k0, *b1 = b0 + nrhs, *b2 = b1 + nrhs, *b3 = b2 + nrhs;
        rti_real d;
        for (j = 3; j >= 0; --j) {
            rti_real *bj = b + nrhs * (k0 + j);
            rti_int l;
            for (l = 3; l > j; --l)
                rti_lu_row_axpy(bj, lu[k0 + j + n * (k0 + l)], b + nrhs * (k0 + l), nrhs);
            d = 1 / lu[(k0 + j) + n * (k0 + j)];
            for (c = 0; c < nrhs; ++c)
                bj[c] *= d;
        }
        for (i = 0; i < k0; ++i) {
            m[0] = lu[i + n * (k0 + 3)];
            m[1] = lu[i + n * (k0 + 2)];
            m[2] = lu[i + n * (k0 + 1)];
            m[3] = lu[i + n * k0];
            rti_lu_row_axpy4(b + nrhs * i, m, b3, b2, b1, b0, nrhs);
        }
    }
    for (k = k0 + 3; k >= 0; --k) {
        rti_real *bk = b + nrhs * k;
        const rti_real d = 1 / lu[k + n * k];
        for (c = 0; c < nrhs; ++c)
            bk[c] *= d;
        for (i = 0; i < k; ++i)
            rti_lu_row_axpy(b + nrhs * i, lu[i + n * k], bk, nrhs);
    }
}

#endif
