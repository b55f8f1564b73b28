/* Part of qp_dense.c (included there: one translation unit, so these helpers stay
 * static): the blocked Cholesky factorisation of H (+ eps I), whose blocks of columns
 * the threads of a parallel region may share (the spin-wait team: each thread claims
 * the next block from a counter and waits for the blocks before it on another). */

/* Columns k0 .. k1-1 of L take the updates of the four columns c0..c3 (at j, a group
 * of the current panel) over rows k..nc-1 of column k (row k, the diagonal, in dg[k]):
 * (((ck - c0 l0) - c1 l1) - c2 l2) - c3 l3, the roundings of one column at a time with
 * a quarter of the passes over ck; zero multipliers skip the update. */
static void rti_qp_chol_update4(rti_real *L, rti_real *dg, rti_int n, rti_int nc, rti_int j,
                                rti_int k0, rti_int k1)
{
    const rti_real *c0 = L + j * n, *c1 = c0 + n, *c2 = c1 + n, *c3 = c2 + n;
    rti_real l0, l1, l2, l3, *ck;
    rti_int i, k;
    for (k = k0; k < k1; ++k) {
        l0 = c0[k];
        l1 = c1[k];
        l2 = c2[k];
        l3 = c3[k];
        if (l0 == 0 && l1 == 0 && l2 == 0 && l3 == 0) {
            continue;
        }
        ck = L + k * n;
        dg[k] = dg[k] - c0[k] * l0 - c1[k] * l1 - c2[k] * l2 - c3[k] * l3;
        for (i = k + 1; i < nc; ++i) {
            ck[i] = ck[i] - c0[i] * l0 - c1[i] * l1 - c2[i] * l2 - c3[i] * l3;
        }
    }
}

/* Factors the coupled columns j0 .. j1-1 of L (a panel; all earlier panels' updates
 * applied): groups of four columns, each column taking the updates of its group's
 * earlier columns one by one, then the later columns of the panel the whole group's.
 * A column's diagonal entry is in dinv until its pivot is taken, then 1 / pivot (L's
 * array holds its strict lower triangle only: the caller's H may have the rest).
 * Returns 1 on a pivot below thr, 2 when the panel ends the coupled block with a
 * group of fewer than four columns (nothing after it to update), 0 otherwise. */
static rti_int rti_qp_chol_panel(rti_qp_workspace *w, rti_int j0, rti_int j1, rti_real thr)
{
    rti_int n = w->n, nc = w->ncpl, i, j, t, u, nb;
    rti_real s, *cj, *ck, lkj, *L = w->L;
    for (j = j0; j < j1; j += 4) {
        nb = nc - j < 4 ? nc - j : 4;
        for (t = j; t < j + nb; ++t) {
            cj = L + t * n;
            for (u = j; u < t; ++u) {
                ck = L + u * n;
                lkj = ck[t];
                w->dinv[t] -= ck[t] * lkj;
                for (i = t + 1; i < nc; ++i) {
                    cj[i] -= ck[i] * lkj;
                }
            }
            s = w->dinv[t];
            if (!(s > thr)) {
                return 1;
            }
            s = sqrt(s);
            s = 1 / s;
            w->dinv[t] = s;
            for (i = t + 1; i < nc; ++i) {
                cj[i] *= s;
            }
        }
        if (nb < 4) {
            return 2;
        }
        rti_qp_chol_update4(L, w->dinv, n, nc, j, j + 4, j1);
    }
    return 0;
}

#ifdef _OPENMP
/* The threads of a parallel part whose threads wait for each other by spinning (the
 * Cholesky's blocks, the condensing's rounds): the setting, but no more than there are
 * processors, where a waiting thread would spin through the time slice of the thread
 * it waits for. The results do not depend on the count. */
static int rti_qp_team(rti_int threads)
{
    int procs = omp_get_num_procs();
    return threads < procs ? (int)threads : procs;
}
#endif

/* Columns per block of the Cholesky factorisation (a multiple of four). */
#define RTI_QP_BLOCK 8

/* Cholesky P (H + eps I) P' = L L' in the internal order (position p holds variable
 * perm[p]; L column-major, its strict lower triangle, from the lower triangle of H,
 * its inverse diagonal in dinv), left-looking by blocks of columns so the inner loops run down contiguous
 * columns: block b takes the updates of blocks 0 .. b-1 in their order, then is
 * factored (rti_qp_chol_panel). The decoupled variables (no off-diagonal entry in H)
 * come last, from position ncpl on: their part of L is diagonal, and the coupled
 * columns are factored over rows 0..ncpl-1 only. In three parts, so that the threads
 * of a parallel region can share the blocks: rti_qp_chol_start sets the blocks up,
 * every thread that takes part calls rti_qp_chol_blocks, which claims blocks one at a
 * time from a counter until none is left (claimed in order, so each block's thread
 * waits only for blocks claimed before it, on a counter of the blocks done: they
 * finish in order, each needing the one before it; each thread copies its blocks from
 * H itself, so there is no barrier at all, and a thread goes on with the updates from
 * the blocks that are done while the next is factored), and rti_qp_chol_finish, once
 * every block is done, the decoupled part. Every column's arithmetic is the same
 * whichever thread does it (the updates in the blocks' order), so the factor is
 * bitwise independent of the threads. */
static void rti_qp_chol_start(rti_qp_workspace *w, rti_real eps, rti_real thr)
{
    w->chol_eps = eps;
    w->chol_thr = thr;
    w->chol_next = 0;
    w->chol_done = 0;
    w->chol_status = 0;
}

/* Waits until n blocks of the Cholesky are done (by any thread). */
static void rti_qp_chol_wait(rti_qp_workspace *w, rti_int n)
{
    rti_int seen;
    do {
#ifdef _OPENMP
#pragma omp atomic read seq_cst
#endif
        seen = w->chol_done;
        if (seen < n) {
            RTI_SPIN_PAUSE();
        }
    } while (seen < n);
}

static void rti_qp_chol_blocks(rti_qp_workspace *w)
{
    rti_int n = w->n, nc = w->ncpl, i, j, pi, pj, b, p, q, j0, j1, st;
    rti_int nblk = (nc + RTI_QP_BLOCK - 1) / RTI_QP_BLOCK;
    const rti_int *perm = w->perm;
    const rti_real *H = w->H;
    rti_real *cj, *L = w->L;
    for (;;) {
#ifdef _OPENMP
#pragma omp atomic capture seq_cst
#endif
        b = w->chol_next++;
        if (b >= nblk) {
            return;
        }
        j0 = b * RTI_QP_BLOCK;
        j1 = j0 + RTI_QP_BLOCK < nc ? j0 + RTI_QP_BLOCK : nc;
        for (j = j0; j < j1; ++j) { /* the block from H, by the thread that owns it */
            cj = L + j * n;
            pj = perm[j];
            w->dinv[j] = H[pj * n + pj] + w->chol_eps;
            for (i = j + 1; i < nc; ++i) {
                pi = perm[i];
                cj[i] = pi >= pj ? H[pi * n + pj] : H[pj * n + pi];
            }
        }
        st = 0;
        for (p = 0; p < b && st == 0; ++p) {
            rti_qp_chol_wait(w, p + 1);
#ifdef _OPENMP
#pragma omp atomic read seq_cst
#endif
            st = w->chol_status; /* set before done counted the failed block */
            for (q = p * RTI_QP_BLOCK; st == 0 && q < (p + 1) * RTI_QP_BLOCK; q += 4) {
                rti_qp_chol_update4(L, w->dinv, n, nc, q, j0, j1);
            }
        }
        if (st == 0 && rti_qp_chol_panel(w, j0, j1, w->chol_thr) == 1) {
#ifdef _OPENMP
#pragma omp atomic write seq_cst
#endif
            w->chol_status = 1;
        }
#ifdef _OPENMP
#pragma omp atomic seq_cst
#endif
        ++w->chol_done; /* also after a failure: no thread waits for ever */
    }
}

/* 0 on success, 1 if a pivot is below thr (singular or indefinite). */
static rti_int rti_qp_chol_finish(rti_qp_workspace *w)
{
    rti_int n = w->n, j, pj;
    rti_real s;
    if (w->chol_status == 1) {
        return 1;
    }
    for (j = w->ncpl; j < n; ++j) { /* the decoupled part: a diagonal */
        pj = w->perm[j];
        s = (w->fix[pj] ? 1 : w->H[pj * n + pj]) + w->chol_eps;
        if (!(s > w->chol_thr)) {
            return 1;
        }
        s = sqrt(s);
        w->dinv[j] = 1 / s;
    }
    return 0;
}


/* The Cholesky's blocks once set up, with OpenMP and settings.threads > 1 in a parallel
 * region of their own; called inside a parallel region, on its thread alone. */
static void rti_qp_chol_run(rti_qp_workspace *w)
{
#ifdef _OPENMP
    /* the team only when it is used: rti_qp_team makes a system call */
    if (w->settings.threads > 1 && w->ncpl >= 32 && !omp_in_parallel()) {
#pragma omp parallel num_threads(rti_qp_team(w->settings.threads))
        rti_qp_chol_blocks(w);
        return;
    }
#endif
    rti_qp_chol_blocks(w);
}

/* The whole Cholesky of w->H (+ eps I): 0 on success, 1 on a pivot below thr. */
static rti_int rti_qp_cholesky(rti_qp_workspace *w, rti_real eps, rti_real thr)
{
    rti_qp_chol_start(w, eps, thr);
    rti_qp_chol_run(w);
    return rti_qp_chol_finish(w);
}
