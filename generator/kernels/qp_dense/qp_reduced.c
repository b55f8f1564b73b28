/* Part of qp_dense.c (included there: one translation unit, so these helpers stay
 * static): the solve of a reduced factorisation. The fixed bounds' products with H and
 * A, the QP over the variables not fixed, and the check of the fixed bounds'
 * multipliers, which releases those with the wrong sign. */

/* y = H x from the lower triangle of H (row-major), by rows: each row's part left of
 * the diagonal gives y_i a dot product (rows with rows[i] != 0 only) and, with x_i, an
 * axpy into y_0..y_{i-1}; both run along the contiguous row. */
static void rti_qp_sym_matvec(rti_int n, const rti_real *H, const rti_real *x,
                              const rti_int *rows, rti_real *y)
{
    rti_int i, j;
    const rti_real *h;
    rti_real xi;
    for (i = 0; i < n; ++i) {
        y[i] = 0;
    }
    for (i = 0; i < n; ++i) {
        h = H + i * n;
        xi = x[i];
        if (rows == 0 || rows[i]) {
            y[i] += rti_qp_dot(0, i, h, x) + h[i] * xi;
        }
        if (xi != 0) {
            for (j = 0; j < i; ++j) {
                y[j] += h[j] * xi;
            }
        }
    }
}

/* H_{:,fix} b and A_{:,fix} b for the fixed values b of this solve (lower triangle of
 * H), kept until b or the factorisation changes; 0 if a fixed bound vanished (that
 * variable released). */
static rti_int rti_qp_fixed_products(rti_qp_workspace *w, const rti_real *lb,
                                     const rti_real *ub)
{
    rti_int n = w->n, i, j, same = w->hb_valid;
    const rti_real *H = w->H;
    rti_real b;
    for (j = 0; j < n; ++j) {
        if (w->fix[j]) {
            b = w->fix[j] > 0 ? lb[j] : ub[j];
            if (!(b > -RTI_INF && b < RTI_INF)) {
                w->fix[j] = 0; /* the bound vanished: the variable is free */
                return 0;
            }
            same = same && b == w->bf[j];
            w->bf[j] = b;
        }
    }
    if (same) {
        return 1;
    }
    /* column by column over the fixed variables with b != 0 (at zero torque, say, none
     * are): H's column j is row j's part left of the diagonal, then down column j */
    for (i = 0; i < n; ++i) {
        w->hb[i] = 0;
    }
    for (i = 0; i < w->m; ++i) {
        w->ab[i] = 0;
    }
    for (j = 0; j < n; ++j) {
        b = w->fix[j] ? w->bf[j] : 0;
        if (b == 0) {
            continue;
        }
        for (i = 0; i < j; ++i) {
            w->hb[i] += H[j * n + i] * b;
        }
        for (i = j; i < n; ++i) {
            w->hb[i] += H[i * n + j] * b;
        }
        for (i = 0; i < w->m; ++i) {
            w->ab[i] += w->A[i * n + j] * b;
        }
    }
    w->hb_valid = 1;
    return 1;
}

/* The reduced problem of a reduced factorisation: the fixed variables at their
 * bounds b (from this solve's lb, ub), gr = g + H_{:,fix} b over the others and
 * -b over the fixed ones (the factored block is I there, so they stay at b), no
 * bounds on the fixed variables, and the rows over the other variables: bounds less
 * A_{:,fix} b, normals without the fixed variables (rti_qp_project), values
 * A z - A_{:,fix} b (rti_qp_row_values); solved warm from the reduced active set.
 * Then the fixed bounds' multipliers, lam_j = -(H z + g + A' lam_A)_j, must have their
 * sign; with the fixed bounds back in the active set's view, RTI_QP_SOLVED is the
 * full QP's answer. RTI_QP_RELEASE: a bound vanished or had the wrong sign and was
 * released (its fix[] cleared), the reduced factorisation without it is next; any
 * other status is a failure of the reduced problem, the full factorisation is next. */
static rti_int rti_qp_solve_reduced(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                                    const rti_real *ub, const rti_real *lbA,
                                    const rti_real *ubA, rti_int *iter)
{
    rti_int n = w->n, m = w->m, i, j, k, c, status, released;
    const rti_real *H = w->H, *A = w->A;
    rti_real ginf = 1, tol;
    for (k = w->nown; k < w->nact; ++k) {
        w->cstate[w->act[k]] = 0;
    }
    w->nact = w->nown;
    if (!rti_qp_fixed_products(w, lb, ub)) {
        return RTI_QP_RELEASE;
    }
    for (i = 0; i < n; ++i) {
        ginf = rti_fmax(ginf, rti_fabs(g[i]));
        if (w->fix[i]) {
            w->gr[i] = -w->bf[i];
            w->lbr[i] = -RTI_INF;
            w->ubr[i] = RTI_INF;
        } else {
            w->gr[i] = g[i] + w->hb[i];
            w->lbr[i] = lb[i];
            w->ubr[i] = ub[i];
        }
    }
    for (i = 0; i < m; ++i) {
        w->lbAr[i] = lbA[i] - w->ab[i];
        w->ubAr[i] = ubA[i] - w->ab[i];
    }
    status = rti_qp_inner(w, w->gr, w->lbr, w->ubr, w->lbAr, w->ubAr, iter);
    w->nown = w->nact; /* the reduced problem's active set as the solve left it */
    if (status != RTI_QP_SOLVED) {
        return status;
    }
    tol = w->settings.tol_primal * ginf;
    released = 0;
    /* t = (H z + g + A' lam_A) at the fixed variables = their lam's negative: H z from
     * hb (the fixed part) and H z_free, lam_A over the active rows; kept in gr */
    for (i = 0; i < n; ++i) {
        w->tmp[i] = w->fix[i] ? 0 : w->z[i];
    }
    rti_qp_sym_matvec(n, H, w->tmp, w->fix, w->gr);
    for (j = 0; j < n; ++j) {
        if (w->fix[j]) {
            w->gr[j] += g[j] + w->hb[j];
        }
    }
    for (k = 0; k < w->nown; ++k) {
        c = w->act[k];
        if (c >= n) {
            const rti_real *a = A + (c - n) * n, lk = w->side[k] * w->u[k];
            for (j = 0; j < n; ++j) {
                if (w->fix[j]) {
                    w->gr[j] -= a[j] * lk;
                }
            }
        }
    }
    for (j = 0; j < n; ++j) {
        /* lam_j = -t: <= 0 at an active lower bound, >= 0 at an upper one; a bound
         * whose multiplier has the wrong sign is released */
        if (w->fix[j] && (w->fix[j] > 0 ? w->gr[j] < -tol : w->gr[j] > tol)) {
            w->fix[j] = 0;
            released = 1;
        }
    }
    if (released) {
        return RTI_QP_RELEASE;
    }
    for (j = 0; j < n; ++j) {
        if (w->fix[j]) {
            w->u[w->nact] = w->fix[j] > 0 ? w->gr[j] : -w->gr[j]; /* u = -side lam */
            w->act[w->nact] = j;
            w->side[w->nact] = w->fix[j];
            w->cstate[j] = 1;
            w->nact += 1;
        }
    }
    return RTI_QP_SOLVED;
}
