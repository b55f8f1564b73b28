/* Part of qp_dense.c (included there: one translation unit, so these helpers stay
 * static): the factorisation. Its Hessian part (which variables are coupled, the
 * internal order, the reduced factorisation's choice of fixed bounds, the Cholesky
 * around them), its rows part (the rows' norms and Q1, R rebuilt for the kept active
 * set, with the short cuts for bounds), and the public rti_qp_factor* calls. */

/* Which variables are coupled (into iscr[0..n)): variable i is when an entry of the
 * lower triangle in its row (H[i][j], j < i) or its column (H[j][i], j > i) is
 * nonzero; the search stops at the first, so a coupled variable costs a few reads and
 * a decoupled one 2 n. */
static void rti_qp_coupling(rti_qp_workspace *w, const rti_real *H)
{
    rti_int n = w->n, i, j, *cpl = w->iscr;
    const rti_real *h;
    for (i = 0; i < n; ++i) {
        h = H + i * n;
        for (j = 0; j < i && h[j] == 0; ++j) {
        }
        if (j == i) {
            for (j = i + 1; j < n && H[j * n + i] == 0; ++j) {
            }
        }
        cpl[i] = j != n;
    }
}

/* The internal order: coupled variables without an active bound, coupled ones with
 * an active bound (so L^-1 e_i, nonzero from position pinv[i] to ncpl - 1 only, is
 * short for them), decoupled ones (H's row holds only the diagonal) with the fixed
 * variables of a reduced factorisation (their block of the factored matrix is I). */
static void rti_qp_order(rti_qp_workspace *w)
{
    rti_int n = w->n, i, p, cls, *cpl = w->iscr, c;
    p = 0;
    for (cls = 0; cls < 3; ++cls) {
        for (i = 0; i < n; ++i) {
            c = cpl[i] && !w->fix[i];
            if ((cls == 2) == !c && (cls == 2 || (cls == 1) == (w->cstate[i] == 1))) {
                w->perm[p] = i;
                w->pinv[i] = p;
                ++p;
            }
        }
        if (cls == 0) {
            w->nfree = p;
        } else if (cls == 1) {
            w->ncpl = p;
        }
    }
}

/* v = s L^-1 e_p, from position p on (the entries before p are not written) */
static void rti_qp_unit_solve(const rti_qp_workspace *w, rti_int p, rti_int s, rti_real *v)
{
    rti_int i;
    for (i = p; i < w->n; ++i) {
        v[i] = 0;
    }
    v[p] = s;
    rti_qp_lsolve(w, p, v);
}

/* Rebuild step for the bound (c, s) at internal position p = pinv[c] while Q1 holds
 * the (signed) unit vectors of positions p + 1 .. ncpl - 1 only, column k that of
 * position p + q - k (the active bounds of the coupled block, from the last position
 * down): then v = s L^-1 e_p (given, from rti_qp_unit_solve; it may be the storage of
 * Q1's next column) vanishes before position p, Q1' v picks v's entries at those
 * positions and t = v - Q1 Q1' v = v_p e_p, so no Gram-Schmidt is needed and the new
 * column of Q1 is again a unit vector (of its bound's side's sign, up to rounding).
 * Returns 0 (nothing done) when the bound is dependent or Q1 is not as described. */
static rti_int rti_qp_bound_direct(rti_qp_workspace *w, rti_int c, rti_int s,
                                   const rti_real *v)
{
    rti_int n = w->n, q = w->nact, p = w->pinv[c], i;
    const rti_real *Q = w->Q;
    rti_real *t = w->y, *d = w->d, dd = 0, nrm2;
    const rti_qp_settings *st = &w->settings;
    if (q >= n || p + q + 1 != w->ncpl) {
        return 0;
    }
    for (i = p; i < w->ncpl; ++i) {
        dd += v[i] * v[i];
    }
    nrm2 = v[p] * v[p];
    if (!(nrm2 > st->tol_dep * st->tol_dep * dd)) {
        return 0;
    }
    for (i = 0; i < q; ++i) { /* without a stored Q1: its column i is side[i] e_(p+q-i) */
        d[i] = (Q ? Q[p + q - i + i * n] : (rti_real)w->side[i]) * v[p + q - i];
    }
    for (i = 0; i < n; ++i) {
        t[i] = 0;
    }
    t[p] = v[p];
    w->tlo = p;
    w->thi = p;
    w->cstate[c] = 0;
    rti_qp_add_factor(w, c, s, 0, d, t, nrm2);
    return 1;
}

/* Rebuild step for the bound (c, s) of a decoupled variable (position p >= ncpl) while
 * no column of Q1 reaches position p: L^-1 e_p = dinv[p] e_p there, so d = Q1' v = 0
 * and t = v = s dinv[p] e_p, an O(n + q) step instead of a projection (the slacks of
 * soft constraints, mostly at their bound 0). Without a stored Q1, the same holds when no
 * active row touches the variable. Returns 0 (nothing done) otherwise. */
static rti_int rti_qp_decoupled_direct(rti_qp_workspace *w, rti_int c, rti_int s)
{
    rti_int n = w->n, q = w->nact, p, k;
    rti_real *t = w->y, *d = w->d;
    if (c >= n || q >= n) { /* a row (pinv holds the variables only) */
        return 0;
    }
    p = w->pinv[c];
    if (p < w->ncpl) {
        return 0;
    }
    for (k = 0; k < q; ++k) { /* without a stored Q1: no active row touches p (a
                                 reduced factorisation's rows leave fixed ones out) */
        if (w->Q ? w->qlo[k] <= p && p <= w->qhi[k]
                 : w->act[k] >= n && !(w->reduced && w->fix[c]) &&
                       w->A[(w->act[k] - n) * n + c] != 0) {
            return 0;
        }
    }
    for (k = 0; k < n; ++k) {
        t[k] = 0;
    }
    t[p] = s * w->dinv[p];
    for (k = 0; k < q; ++k) {
        d[k] = 0;
    }
    w->tlo = p;
    w->thi = p;
    w->cstate[c] = 0;
    rti_qp_add_factor(w, c, s, 0, d, t, t[p] * t[p]);
    return 1;
}

/* The fixed bounds of a reduced factorisation back into the active set's view (after
 * the factor's own members), with multiplier 0 until a solve computes them. */
static void rti_qp_append_fixed(rti_qp_workspace *w)
{
    rti_int j;
    for (j = 0; j < w->n; ++j) {
        if (w->fix[j] && w->cstate[j] == 0 && w->nact < w->n) {
            w->act[w->nact] = j;
            w->side[w->nact] = w->fix[j];
            w->u[w->nact] = 0;
            w->cstate[j] = 1;
            w->nact += 1;
        }
    }
}

/* rti_qp_solve_reduced: fixed bounds were released (their fix[] cleared); the reduced
 * factorisation without them is next (not a status of the API). */
#define RTI_QP_RELEASE (RTI_QP_STATUS_COUNT + 1)

/* Rounds of releases before a solve factors H in full. */
#define RTI_QP_MAX_RELEASE 4

/* Fewest kept active bounds of coupled variables for which the reduced factorisation
 * (see qp_dense.h) is used. */
#define RTI_QP_MIN_FIXED 4

/* The factorisation's first part, which reads H only, in two parts around its
 * Cholesky's blocks (rti_qp_chol_blocks), so that the threads of the caller's parallel
 * region can share them (rti_qp_factor_hessian_begin): first which variables are
 * coupled, whether the factorisation is reduced (when allowed and worthwhile) or of the
 * whole of H, the internal order and the blocks set up; then, once every block is
 * done, the rest of the Cholesky factor, or on its failure the whole factorisation
 * again (of all of H, or with a proximal weight). */
static void rti_qp_factor_h_begin(rti_qp_workspace *w, const rti_real *H,
                                  rti_int allow_reduced, const rti_int *coupled,
                                  rti_real hmax_known)
{
    rti_int n = w->n, i, c, nfix = 0;
    rti_real hmax;
    const rti_qp_settings *st = &w->settings;
    w->factored = 0;
    w->h_factored = 0;
    w->need_full = 0;
    w->reduced = 0;
    w->hb_valid = 0;
    w->H = H; /* referenced until the next factor (a solve may refactor it) */
    for (i = 0; i < n; ++i) {
        w->fix[i] = 0;
    }
    if (coupled) { /* found by the caller as it wrote H (rti_qp_factor_hessian_begin_known) */
        hmax = hmax_known;
        for (i = 0; i < n; ++i) {
            w->iscr[i] = coupled[i] != 0;
        }
    } else {
        hmax = 0;
        for (i = 0; i < n; ++i) {
            hmax = rti_fmax(hmax, rti_fabs(H[i * n + i]));
        }
        rti_qp_coupling(w, H);
    }
    w->hmax = hmax;
    w->eps = st->prox == 1 ? st->eps_prox * rti_fmax(1, hmax) : 0;
    if (allow_reduced && st->reduce && w->eps == 0) {
        for (i = 0; i < w->nact; ++i) {
            c = w->act[i];
            nfix += c < n && w->iscr[c];
        }
        if (nfix >= RTI_QP_MIN_FIXED) {
            for (i = 0; i < w->nact; ++i) {
                c = w->act[i];
                if (c < n && w->iscr[c]) {
                    w->fix[c] = w->side[i];
                    w->cstate[c] = 0;
                }
            }
            w->reduced = 1;
        }
    }
    w->nfix = w->reduced ? nfix : 0;
    rti_qp_order(w);
    rti_qp_chol_start(w, w->eps, st->tol_singular * rti_fmax(hmax, RTI_QP_TINY));
}

static rti_int rti_qp_factor_h(rti_qp_workspace *w, const rti_real *H, rti_int allow_reduced);

static rti_int rti_qp_factor_h_end(rti_qp_workspace *w)
{
    rti_int n = w->n, i, k;
    const rti_qp_settings *st = &w->settings;
    if (rti_qp_chol_finish(w)) {
        if (w->reduced) { /* the free block is singular: the whole of H decides */
            for (i = 0; i < n; ++i) {
                if (w->fix[i]) {
                    w->cstate[i] = 1;
                }
            }
            return rti_qp_factor_h(w, w->H, 0);
        }
        if (st->prox == 0 || w->eps > 0) {
            return RTI_QP_NOT_POSDEF;
        }
        /* singular (or slightly indefinite by rounding): proximal weight, raised
         * a hundredfold at a time until H + eps I factors */
        w->eps = st->eps_prox * rti_fmax(1, w->hmax);
        for (k = 0; rti_qp_cholesky(w, w->eps, 0); ++k) {
            if (k == 3) {
                w->eps = 0;
                return RTI_QP_NOT_POSDEF;
            }
            w->eps *= 100;
        }
    }
    if (w->reduced) { /* the variables not fixed, in order (the rows' part gathers them) */
        w->nf = 0;
        for (i = 0; i < n; ++i) {
            if (!w->fix[i]) {
                w->fidx[w->nf++] = i;
            }
        }
    }
    w->h_factored = 1;
    return RTI_QP_SOLVED;
}

static rti_int rti_qp_factor_h(rti_qp_workspace *w, const rti_real *H, rti_int allow_reduced)
{
    rti_qp_factor_h_begin(w, H, allow_reduced, 0, 0);
    rti_qp_chol_run(w);
    return rti_qp_factor_h_end(w);
}

/* Rows r0 .. r1-1 of the rows' part: the rows' norms (a reduced factorisation's over
 * the variables not fixed, read in place through fidx). Reads only what
 * rti_qp_factor_h left; disjoint row ranges may run at the same time. */
static void rti_qp_rows_prepare(rti_qp_workspace *w, const rti_real *A, rti_int r0,
                                rti_int r1)
{
    rti_int n = w->n, i;
    const rti_real *a;
    for (i = r0; i < r1; ++i) {
        a = A + i * n;
        if (w->reduced) {
            rti_real s = 0, s0 = 0, s1 = 0, s2 = 0, s3 = 0, x;
            rti_int c;
            /* rti_qp_dot of the gathered row with itself: the same sums in its order */
            for (c = 0; c + 3 < w->nf; c += 4) {
                x = a[w->fidx[c]];
                s0 += x * x;
                x = a[w->fidx[c + 1]];
                s1 += x * x;
                x = a[w->fidx[c + 2]];
                s2 += x * x;
                x = a[w->fidx[c + 3]];
                s3 += x * x;
            }
            for (; c < w->nf; ++c) {
                x = a[w->fidx[c]];
                s0 += x * x;
            }
            s = (s0 + s1) + (s2 + s3);
            w->anorm[i] = sqrt(s);
        } else {
            w->anorm[i] = sqrt(rti_qp_dot(0, n, a, a));
        }
    }
}

/* Vector i of the chain (the coupled bounds of the kept active set, from the last
 * internal position down): L^-1 e_p of its variable into column i of Q1 (stored). */
static void rti_qp_chain_vector(rti_qp_workspace *w, rti_int i, const rti_int *bside)
{
    rti_int p = w->ncpl - 1 - i;
    rti_qp_unit_solve(w, p, bside[w->perm[p]], w->Q + i * w->n);
}

/* The rest of the second part, once every row is prepared: Q1, R for the kept active
 * set. */
static void rti_qp_rebuild(rti_qp_workspace *w, const rti_real *A)
{
    rti_int n = w->n, i, q, c, s, nb, nchain, direct, *bside = w->iscr;
    rti_int *oc = w->iscr + n, *os = w->iscr + 2 * n;
    rti_real nrm2, dd;
    const rti_qp_settings *st = &w->settings;
    w->A = A; /* referenced until the next factor */
    w->h_factored = 0; /* one rows part per Hessian part: it rebuilds the active set */
    /* rebuild Q1, R for the kept active set (drop members now dependent): first the
     * bounds of coupled variables from the last internal position down (each L^-1 e_i
     * then overlaps only the columns before it, over positions pinv[i] .. ncpl - 1),
     * then the other members in their order; the fixed bounds are not members of the
     * reduced problem's active set */
    q = w->nact;
    nb = 0;
    for (i = 0; i < q; ++i) { /* the bounds of decoupled variables first among the rest */
        c = w->act[i];
        if (c < n && w->pinv[c] >= w->ncpl && !w->fix[c]) {
            oc[nb] = c;
            os[nb] = w->side[i];
            ++nb;
        }
    }
    for (i = 0; i < q; ++i) {
        c = w->act[i];
        if (c < n && w->pinv[c] >= w->nfree && w->pinv[c] < w->ncpl) {
            bside[c] = w->side[i];
        } else if (!(c < n && w->pinv[c] >= w->ncpl)) {
            oc[nb] = c;
            os[nb] = w->side[i];
            ++nb;
        }
        w->cstate[c] = 0;
    }
    w->nact = 0;
    /* the chain's vectors L^-1 e_p first: independent of each other (shared among the
     * threads with OpenMP), bound i of the chain into column i of Q1, its place if the
     * chain holds */
    nchain = w->ncpl - w->nfree;
#ifdef _OPENMP
    /* a parallel region only when it is one: an if clause that fails still calls the
     * runtime, which inside the condensing's region makes a team of one (about 1 us) */
    if (!w->Q) {
        /* no stored Q1: each vector is solved where it is used, below */
    } else if (st->threads > 1 && nchain >= 32 && !omp_in_parallel()) {
#pragma omp parallel for schedule(dynamic, 4) num_threads(st->threads)
        for (i = 0; i < nchain; ++i) {
            rti_qp_chain_vector(w, i, bside);
        }
    } else
#endif
    for (i = 0; w->Q && i < nchain; ++i) {
        rti_qp_chain_vector(w, i, bside);
    }
    direct = 1;
    for (i = 0; i < nchain + nb; ++i) {
        if (i < nchain) {
            c = w->perm[w->ncpl - 1 - i];
            s = bside[c];
        } else {
            c = oc[i - nchain];
            s = os[i - nchain];
            direct = 0;
        }
        if (direct && !w->Q) {
            rti_qp_unit_solve(w, w->pinv[c], s, w->tmp);
        }
        if (direct && rti_qp_bound_direct(w, c, s, w->Q ? w->Q + i * n : w->tmp)) {
            continue;
        }
        direct = 0;
        if (rti_qp_decoupled_direct(w, c, s)) {
            continue;
        }
        nrm2 = rti_qp_project(w, c, s, w->tmp, w->d, w->y, &dd);
        if (w->nact < n && nrm2 > st->tol_dep * st->tol_dep * dd) {
            rti_qp_add_factor(w, c, s, 0, w->d, w->y, nrm2);
        }
    }
    w->nown = w->nact;
    rti_qp_append_fixed(w);
    w->factored = 1;
}

/* The second part, which needs A: the rows' norms and Q1, R for the kept active set. */
static void rti_qp_factor_a(rti_qp_workspace *w, const rti_real *A)
{
    rti_qp_rows_prepare(w, A, 0, w->m);
    rti_qp_rebuild(w, A);
}

/* The factorisation (rti_qp_factor after its input check; rti_qp_solve when it
 * needs the full one). */
static rti_int rti_qp_factor_with(rti_qp_workspace *w, const rti_real *H, const rti_real *A,
                                  rti_int allow_reduced)
{
    rti_int status = rti_qp_factor_h(w, H, allow_reduced);
    if (status == RTI_QP_SOLVED) {
        rti_qp_factor_a(w, A);
    }
    return status;
}

rti_int rti_qp_factor(rti_qp_workspace *w, const rti_real *H, const rti_real *A)
{
    if (rti_qp_check_finite_lower(w->n, H) != RTI_QP_SOLVED ||
        (w->m > 0 && rti_qp_check_finite(w->m * w->n, A) != RTI_QP_SOLVED)) {
        return RTI_QP_BAD_INPUT;
    }
    return rti_qp_factor_with(w, H, A, 1);
}

rti_int rti_qp_factor_hessian(rti_qp_workspace *w, const rti_real *H)
{
    if (rti_qp_check_finite_lower(w->n, H) != RTI_QP_SOLVED) {
        return RTI_QP_BAD_INPUT;
    }
    return rti_qp_factor_h(w, H, 1);
}

rti_int rti_qp_factor_hessian_prechecked(rti_qp_workspace *w, const rti_real *H)
{
    return rti_qp_factor_h(w, H, 1);
}

void rti_qp_factor_hessian_begin(rti_qp_workspace *w, const rti_real *H)
{
    rti_qp_factor_h_begin(w, H, 1, 0, 0);
}

void rti_qp_factor_hessian_begin_known(rti_qp_workspace *w, const rti_real *H,
                                       const rti_int *coupled, rti_real hmax)
{
    rti_qp_factor_h_begin(w, H, 1, coupled, hmax);
}

void rti_qp_factor_hessian_share(rti_qp_workspace *w)
{
    rti_qp_chol_blocks(w);
}

rti_int rti_qp_factor_hessian_end(rti_qp_workspace *w)
{
    /* the blocks no thread took yet (all of them if no thread shared: a caller that
     * forgot to share gets its factor, not a wait for ever), then those still being
     * factored by the threads that share them */
    rti_qp_chol_blocks(w);
    rti_qp_chol_wait(w, (w->ncpl + RTI_QP_BLOCK - 1) / RTI_QP_BLOCK);
    return rti_qp_factor_h_end(w);
}

rti_int rti_qp_factor_rows(rti_qp_workspace *w, const rti_real *A)
{
    rti_int status = rti_qp_factor_rows_range(w, A, 0, w->m);
    return status == RTI_QP_SOLVED ? rti_qp_factor_rows_finish(w, A) : status;
}

rti_int rti_qp_factor_rows_range(rti_qp_workspace *w, const rti_real *A, rti_int r0,
                                 rti_int r1)
{
    if (!w->h_factored) {
        return RTI_QP_NOT_FACTORED;
    }
    if (r0 < 0 || r1 > w->m || r0 > r1) {
        return RTI_QP_BAD_INPUT;
    }
    if (rti_qp_check_finite((r1 - r0) * w->n, A + r0 * w->n) != RTI_QP_SOLVED) {
        return RTI_QP_BAD_INPUT;
    }
    rti_qp_rows_prepare(w, A, r0, r1);
    return RTI_QP_SOLVED;
}

rti_int rti_qp_factor_rows_finish(rti_qp_workspace *w, const rti_real *A)
{
    if (!w->h_factored) {
        return RTI_QP_NOT_FACTORED;
    }
    rti_qp_rebuild(w, A);
    return RTI_QP_SOLVED;
}
