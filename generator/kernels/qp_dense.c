/* Dense dual active-set QP solver; see qp_dense.h for the method and its use. */
#include <math.h>
#include "rti_types.h"
#include "qp_dense.h"
#ifdef _OPENMP
#include <omp.h>
#endif

void rti_qp_default_settings(rti_qp_settings *s)
{
    s->max_iter = 10000;
    s->max_prox_iter = 2000;
    s->prox = 2;
    s->eps_prox = RTI_QP_EPS_PROX;
    s->tol_primal = RTI_QP_TOL_PRIMAL;
    s->tol_dual = RTI_QP_TOL_DUAL;
    s->tol_dep = RTI_QP_TOL_DEP;
    s->tol_singular = RTI_QP_TOL_SINGULAR;
    s->threads = 1;
    s->reduce = 1;
}

rti_int rti_qp_init(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                    rti_int *ibuf)
{
    rti_int i;
    rti_real *p = rbuf;
    if (n < 1 || m < 0 || rbuf == 0 || ibuf == 0) {
        return RTI_QP_BAD_INPUT;
    }
    w->n = n;
    w->m = m;
    rti_qp_default_settings(&w->settings);
    w->L = p; p += n * n;
    w->Q = p; p += n * n;
    w->R = p; p += n * n;
    w->z = p; p += n;
    w->lam = p; p += n + m;
    w->zdir = p; p += n;
    w->d = p; p += n;
    w->r = p; p += n;
    w->u = p; p += n;
    w->y = p; p += n;
    w->gk = p; p += n;
    w->zk = p; p += n;
    w->tmp = p; p += n;
    w->dinv = p; p += n;
    w->av = p; p += m;
    w->anorm = p; p += m;
    w->gr = p; p += n;
    w->lbr = p; p += n;
    w->ubr = p; p += n;
    w->lbAr = p; p += m;
    w->ubAr = p; p += m;
    w->bf = p; p += n;
    w->hb = p; p += n;
    w->ab = p; p += m;
    w->zf = p; p += n;
    w->Ar = p;
    w->act = ibuf;
    w->side = ibuf + n;
    w->cstate = ibuf + 2 * n;
    w->perm = w->cstate + n + m;
    w->pinv = w->perm + n;
    w->qlo = w->pinv + n;
    w->qhi = w->qlo + n;
    w->iscr = w->qhi + n;
    w->fix = w->iscr + 3 * n;
    w->fidx = w->fix + n;
    for (i = 0; i < n; ++i) {
        w->perm[i] = i;
        w->pinv[i] = i;
        w->fix[i] = 0;
        w->fidx[i] = i;
    }
    w->nf = n;
    w->reduced = 0;
    w->nfix = 0;
    w->nown = 0;
    w->need_full = 0;
    w->hb_valid = 0;
    w->ncpl = n;
    w->nfree = n;
    for (i = 0; i < n + m; ++i) {
        w->cstate[i] = 0;
        w->lam[i] = 0;
    }
    for (i = 0; i < n; ++i) {
        w->z[i] = 0;
    }
    w->H = 0;
    w->A = 0;
    w->eps = 0;
    w->nact = 0;
    w->factored = 0;
    w->h_factored = 0;
    w->have_z = 0;
    w->iter = 0;
    w->prox_iter = 0;
    w->solver = RTI_QP_SOLVER_NONE;
    return RTI_QP_SOLVED;
}

void rti_qp_cold_start(rti_qp_workspace *w)
{
    rti_int i;
    for (i = 0; i < w->nact; ++i) {
        w->cstate[w->act[i]] = 0;
    }
    w->nact = 0;
    w->nown = 0;
    w->have_z = 0;
    if (w->reduced) {
        w->need_full = 1; /* the fixed bounds go with the rest of the active set */
    }
}

/* sum of a[i] b[i] over i in [lo, hi), four independent partial sums (the loop is a
 * chain of dependent additions otherwise) */
static rti_real rti_qp_dot(rti_int lo, rti_int hi, const rti_real *a, const rti_real *b)
{
    rti_int i;
    rti_real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (i = lo; i + 3 < hi; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < hi; ++i) {
        s0 += a[i] * b[i];
    }
    return (s0 + s1) + (s2 + s3);
}

/* v = L^-1 v in place (L column-major lower, internal order), from index lo on
 * (v[0..lo) must be 0); the decoupled variables (from ncpl on) only scale. Four
 * columns of L at a time: their own rows first, then every later entry takes the
 * four updates in one pass, ((((v_i - l0 t0) - l1 t1) - l2 t2) - l3 t3), the roundings
 * of column-at-a-time substitution with a quarter of the passes over v; zero entries
 * skip their columns, so sparse right-hand sides cost little. */
static void rti_qp_lsolve(const rti_qp_workspace *w, rti_int lo, rti_real *v)
{
    rti_int n = w->n, nc = w->ncpl, i, j;
    const rti_real *L = w->L, *dinv = w->dinv, *c0, *c1, *c2, *c3;
    rti_real t0, t1, t2, t3;
    for (j = lo; j + 4 <= nc; j += 4) {
        c0 = L + j * n;
        c1 = c0 + n;
        c2 = c1 + n;
        c3 = c2 + n;
        t0 = v[j] * dinv[j];
        t1 = (v[j + 1] - c0[j + 1] * t0) * dinv[j + 1];
        t2 = (v[j + 2] - c0[j + 2] * t0 - c1[j + 2] * t1) * dinv[j + 2];
        t3 = (v[j + 3] - c0[j + 3] * t0 - c1[j + 3] * t1 - c2[j + 3] * t2) * dinv[j + 3];
        v[j] = t0;
        v[j + 1] = t1;
        v[j + 2] = t2;
        v[j + 3] = t3;
        if (t0 == 0 && t1 == 0 && t2 == 0 && t3 == 0) {
            continue;
        }
        for (i = j + 4; i < nc; ++i) {
            v[i] = v[i] - c0[i] * t0 - c1[i] * t1 - c2[i] * t2 - c3[i] * t3;
        }
    }
    for (; j < nc; ++j) {
        t0 = v[j] * dinv[j];
        v[j] = t0;
        if (t0 != 0) {
            c0 = L + j * n;
            for (i = j + 1; i < nc; ++i) {
                v[i] -= c0[i] * t0;
            }
        }
    }
    for (j = lo > nc ? lo : nc; j < n; ++j) {
        v[j] *= dinv[j];
    }
}

/* v = L^-T v in place */
static void rti_qp_ltsolve(const rti_qp_workspace *w, rti_real *v)
{
    rti_int n = w->n, nc = w->ncpl, i, k;
    const rti_real *L = w->L, *col;
    rti_real t0, t1;
    for (i = nc; i < n; ++i) {
        v[i] *= w->dinv[i];
    }
    for (i = nc - 1; i >= 0; --i) {
        col = L + i * n;
        t0 = v[i];
        t1 = 0;
        for (k = i + 1; k + 1 < nc; k += 2) {
            t0 -= col[k] * v[k];
            t1 -= col[k + 1] * v[k + 1];
        }
        if (k < nc) {
            t0 -= col[k] * v[k];
        }
        v[i] = (t0 + t1) * w->dinv[i];
    }
}

/* Projection of the normal of constraint c on side s: v = L^-1 n_c (|v|^2 in *dd),
 * d[0..q) = Q1' v and t = v - Q1 d (Gram-Schmidt, repeated once when it cancels);
 * returns |t|^2. In the basis J = L^-T Q these are d = J' n_c, |J2' n_c|^2, and
 * J2 J2' n_c = L^-T t. Vectors in the internal order; t vanishes outside
 * [w->tlo, w->thi], and column k of Q1 outside [qlo[k], qhi[k]]. */
static rti_real rti_qp_project(rti_qp_workspace *w, rti_int c, rti_int s,
                               rti_real *v, rti_real *d, rti_real *t, rti_real *dd)
{
    rti_int n = w->n, q = w->nact, i, k, lo, hi, pass, changed, a0, a1;
    const rti_real *Q = w->Q, *col, *a;
    const rti_int *pinv = w->pinv;
    rti_real x, vv, tt;
    for (i = 0; i < n; ++i) {
        v[i] = 0;
    }
    if (c < n) {
        lo = pinv[c];
        v[lo] = s;
    } else if (w->reduced) { /* the row over the variables not fixed */
        a = w->Ar + (c - n) * w->nf;
        lo = n;
        for (i = 0; i < w->nf; ++i) {
            if (a[i] != 0) {
                k = pinv[w->fidx[i]];
                v[k] = s * a[i];
                lo = k < lo ? k : lo;
            }
        }
    } else {
        a = w->A + (c - n) * n;
        lo = n;
        for (i = 0; i < n; ++i) {
            if (a[i] != 0) {
                k = pinv[i];
                v[k] = s * a[i];
                lo = k < lo ? k : lo;
            }
        }
    }
    rti_qp_lsolve(w, lo, v);
    hi = n - 1;
    while (hi >= lo && v[hi] == 0) {
        --hi;
    }
    vv = 0;
    for (i = lo; i <= hi; ++i) {
        vv += v[i] * v[i];
        t[i] = v[i];
    }
    for (i = 0; i < lo; ++i) {
        t[i] = 0;
    }
    for (i = hi + 1; i < n; ++i) {
        t[i] = 0;
    }
    *dd = vv;
    for (k = 0; k < q; ++k) {
        d[k] = 0;
    }
    tt = vv;
    for (pass = 0; pass < 2; ++pass) {
        changed = 0;
        for (k = 0; k < q; ++k) {
            a0 = w->qlo[k] > lo ? w->qlo[k] : lo;
            a1 = w->qhi[k] < hi ? w->qhi[k] : hi;
            if (a0 > a1) {
                continue;
            }
            col = Q + k * n;
            x = rti_qp_dot(a0, a1 + 1, col, t);
            if (x != 0) {
                d[k] += x;
                a0 = w->qlo[k];
                a1 = w->qhi[k];
                for (i = a0; i <= a1; ++i) {
                    t[i] -= col[i] * x;
                }
                lo = a0 < lo ? a0 : lo;
                hi = a1 > hi ? a1 : hi;
                changed = 1;
            }
        }
        if (!changed) {
            break;
        }
        tt = 0;
        for (i = lo; i <= hi; ++i) {
            tt += t[i] * t[i];
        }
        /* twice is enough (a first pass that changed nothing is exact), and a pass that
         * kept more than half of |t|^2 did not cancel (Daniel-Gragg-Kaufman-Stewart) */
        if (tt > 0.5 * vv) {
            break;
        }
        vv = tt;
    }
    w->tlo = lo;
    w->thi = hi;
    return tt;
}

/* append constraint (c, s) with multiplier mu; d = Q1' v and t = v - Q1 d from
 * rti_qp_project, nrm2 = |t|^2 > 0: Q1 gains t / |t|, R gains column [d; |t|] */
static void rti_qp_add_factor(rti_qp_workspace *w, rti_int c, rti_int s, rti_real mu,
                              const rti_real *d, const rti_real *t, rti_real nrm2)
{
    rti_int n = w->n, q = w->nact, k;
    rti_real *Qc = w->Q + q * n, *R = w->R;
    rti_real h = sqrt(nrm2), hinv = 1 / h;
    for (k = 0; k < n; ++k) {
        Qc[k] = t[k] * hinv;
    }
    for (k = 0; k < q; ++k) {
        R[k + q * n] = d[k];
    }
    R[q + q * n] = h;
    w->qlo[q] = w->tlo;
    w->qhi[q] = w->thi;
    w->act[q] = c;
    w->side[q] = s;
    w->u[q] = mu;
    w->cstate[c] = 1;
    w->nact = q + 1;
}

/* sqrt(a^2 + b^2) without underflow or overflow */
static rti_real rti_qp_hypot(rti_real a, rti_real b)
{
    rti_real s = sqrt(a * a + b * b);
    if (s > RTI_QP_HYPOT_SMALL || s == 0) {
        return s; /* no underflow */
    }
    s = rti_fmax(rti_fabs(a), rti_fabs(b));
    if (s == 0) {
        return 0;
    }
    a /= s;
    b /= s;
    return s * sqrt(a * a + b * b);
}

/* remove the active constraint at position k; restore R upper triangular, rotating the
 * columns of Q1 alike (the last one leaves the basis) */
static void rti_qp_drop_factor(rti_qp_workspace *w, rti_int k)
{
    rti_int n = w->n, q = w->nact, i, j, l, lo, hi;
    rti_real *J = w->Q, *R = w->R;
    rti_real cc, ss, h, xny, t1, t2;
    w->cstate[w->act[k]] = 0;
    for (i = k; i < q - 1; ++i) {
        w->act[i] = w->act[i + 1];
        w->side[i] = w->side[i + 1];
        w->u[i] = w->u[i + 1];
        for (j = 0; j <= i + 1; ++j) {
            R[j + i * n] = R[j + (i + 1) * n];
        }
    }
    for (j = 0; j < q; ++j) {
        R[j + (q - 1) * n] = 0;
    }
    q -= 1;
    w->nact = q;
    for (j = k; j < q; ++j) {
        cc = R[j + j * n];
        ss = R[j + 1 + j * n];
        if (ss == 0) {
            continue;
        }
        h = rti_qp_hypot(cc, ss);
        cc /= h;
        ss /= h;
        R[j + 1 + j * n] = 0;
        if (cc < 0) {
            R[j + j * n] = -h;
            cc = -cc;
            ss = -ss;
        } else {
            R[j + j * n] = h;
        }
        xny = ss / (1 + cc);
        for (l = j + 1; l < q; ++l) {
            t1 = R[j + l * n];
            t2 = R[j + 1 + l * n];
            R[j + l * n] = t1 * cc + t2 * ss;
            R[j + 1 + l * n] = xny * (t1 + R[j + l * n]) - t2;
        }
        lo = w->qlo[j] < w->qlo[j + 1] ? w->qlo[j] : w->qlo[j + 1];
        hi = w->qhi[j] > w->qhi[j + 1] ? w->qhi[j] : w->qhi[j + 1];
        w->qlo[j] = w->qlo[j + 1] = lo;
        w->qhi[j] = w->qhi[j + 1] = hi;
        for (l = lo; l <= hi; ++l) {
            t1 = J[l + j * n];
            t2 = J[l + (j + 1) * n];
            J[l + j * n] = t1 * cc + t2 * ss;
            J[l + (j + 1) * n] = xny * (J[l + j * n] + t1) - t2;
        }
    }
}

/* r = R^-1 d (q x q upper triangular, column-major with leading dimension n) */
static void rti_qp_rsolve(const rti_qp_workspace *w, const rti_real *d, rti_real *r)
{
    rti_int n = w->n, q = w->nact, i, k;
    const rti_real *R = w->R;
    rti_real t;
    for (i = q - 1; i >= 0; --i) {
        t = d[i];
        for (k = i + 1; k < q; ++k) {
            t -= R[i + k * n] * r[k];
        }
        r[i] = t / R[i + i * n];
    }
}

/* bounds of constraint c: lo, hi */
static void rti_qp_bounds_of(const rti_qp_workspace *w, rti_int c, const rti_real *lb,
                             const rti_real *ub, const rti_real *lbA,
                             const rti_real *ubA, rti_real *lo, rti_real *hi)
{
    if (c < w->n) {
        *lo = lb[c];
        *hi = ub[c];
    } else {
        *lo = lbA[c - w->n];
        *hi = ubA[c - w->n];
    }
}

static rti_int rti_qp_is_eq(rti_real lo, rti_real hi)
{
    return lo == hi && lo > -RTI_INF && hi < RTI_INF;
}

/* value of constraint c at z (row values from w->av) */
static rti_real rti_qp_value(const rti_qp_workspace *w, rti_int c)
{
    return c < w->n ? w->z[c] : w->av[c - w->n];
}

static void rti_qp_row_values(rti_qp_workspace *w)
{
    rti_int n = w->n, i;
    const rti_real *a;
    if (w->reduced) { /* the rows over the variables not fixed (z = b at the others) */
        for (i = 0; i < w->nf; ++i) {
            w->zf[i] = w->z[w->fidx[i]];
        }
        for (i = 0; i < w->m; ++i) {
            w->av[i] = rti_qp_dot(0, w->nf, w->Ar + i * w->nf, w->zf);
        }
        return;
    }
    for (i = 0; i < w->m; ++i) {
        a = w->A + i * n;
        w->av[i] = rti_qp_dot(0, n, a, w->z);
    }
}

/* primal-dual point of the active set: with v = L^-1 g, y1 = Q1' v and yb = R^-T b,
 * z = L^-T (Q1 (yb + y1) - v) and u = R^-1 (yb + y1) (in the basis J = L^-T Q:
 * z = J [R^-T b; -J2' g], u = R^-1 (R^-T b + J1' g)) */
static void rti_qp_active_point(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                                const rti_real *ub, const rti_real *lbA,
                                const rti_real *ubA)
{
    rti_int n = w->n, q = w->nact, i, k, pass, a0, a1;
    const rti_real *Q = w->Q, *R = w->R, *col;
    rti_real *v = w->y, *yb = w->tmp, *z = w->zdir, t, lo, hi;
    for (i = 0; i < n; ++i) {
        v[w->pinv[i]] = g[i];
    }
    rti_qp_lsolve(w, 0, v);
    for (i = 0; i < q; ++i) {
        rti_qp_bounds_of(w, w->act[i], lb, ub, lbA, ubA, &lo, &hi);
        t = w->side[i] > 0 ? lo : -hi;
        for (k = 0; k < i; ++k) {
            t -= R[k + i * n] * yb[k];
        }
        yb[i] = t / R[i + i * n];
    }
    /* z = -(v - Q1 y1), twice (the active rows see only its part in range Q1) */
    for (i = 0; i < n; ++i) {
        z[i] = -v[i];
    }
    for (k = 0; k < q; ++k) {
        w->d[k] = yb[k];
    }
    for (pass = 0; pass < 2; ++pass) {
        for (k = 0; k < q; ++k) {
            col = Q + k * n;
            a0 = w->qlo[k];
            a1 = w->qhi[k];
            t = 0;
            for (i = a0; i <= a1; ++i) {
                t -= col[i] * z[i];
            }
            w->d[k] += t;
            if (t != 0) {
                for (i = a0; i <= a1; ++i) {
                    z[i] += col[i] * t;
                }
            }
        }
    }
    /* z = Q1 yb - (v - Q1 y1) */
    for (k = 0; k < q; ++k) {
        col = Q + k * n;
        t = yb[k];
        if (t != 0) {
            for (i = w->qlo[k]; i <= w->qhi[k]; ++i) {
                z[i] += col[i] * t;
            }
        }
    }
    rti_qp_ltsolve(w, z);
    for (i = 0; i < n; ++i) {
        w->z[i] = z[w->pinv[i]];
    }
    rti_qp_rsolve(w, w->d, w->u);
}

/* one dual active-set solve with linear term g, warm started from the active set;
 * *iter counts active-set changes against the cap */
static rti_int rti_qp_inner(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                            const rti_real *ub, const rti_real *lbA, const rti_real *ubA,
                            rti_int *iter)
{
    rti_int n = w->n, m = w->m, nc = n + m;
    rti_int i, k, c, p, sp, q, kb, dep;
    rti_real lo, hi, v, viol, best, bp, sv, t, t1, t2, nrm2, dd, up, umin, tol;
    const rti_qp_settings *st = &w->settings;
    rti_real *d = w->d, *r = w->r, *zdir = w->zdir;

    /* warm start: drop members whose active side vanished, then wrong-signed ones */
    for (i = w->nact - 1; i >= 0; --i) {
        rti_qp_bounds_of(w, w->act[i], lb, ub, lbA, ubA, &lo, &hi);
        if ((w->side[i] > 0 && lo <= -RTI_INF) || (w->side[i] < 0 && hi >= RTI_INF)) {
            rti_qp_drop_factor(w, i);
            *iter += 1;
        }
    }
    for (;;) {
        rti_qp_active_point(w, g, lb, ub, lbA, ubA);
        kb = -1;
        umin = 0;
        for (i = 0; i < w->nact; ++i) {
            rti_qp_bounds_of(w, w->act[i], lb, ub, lbA, ubA, &lo, &hi);
            if (!rti_qp_is_eq(lo, hi) && w->u[i] < umin) {
                umin = w->u[i];
                kb = i;
            }
        }
        if (kb < 0) {
            break;
        }
        rti_qp_drop_factor(w, kb);
        *iter += 1;
    }
    for (c = 0; c < nc; ++c) {
        if (w->cstate[c] == 2) {
            w->cstate[c] = 0;
        }
    }

    for (;;) {
        rti_qp_row_values(w);
        /* choose: an equality not yet active, else the most violated constraint */
        p = -1;
        sp = 0;
        best = 0;
        for (c = 0; c < nc && p < 0; ++c) {
            if (w->cstate[c] == 0) {
                rti_qp_bounds_of(w, c, lb, ub, lbA, ubA, &lo, &hi);
                if (rti_qp_is_eq(lo, hi)) {
                    p = c;
                    sp = rti_qp_value(w, c) < lo ? 1 : -1;
                }
            }
        }
        for (c = 0; c < nc && p < 0; ++c) {
            if (w->cstate[c] == 1) {
                continue;
            }
            rti_qp_bounds_of(w, c, lb, ub, lbA, ubA, &lo, &hi);
            v = rti_qp_value(w, c);
            if (lo > -RTI_INF) {
                viol = lo - v;
                if (viol > st->tol_primal * rti_fmax(1, rti_fabs(lo))) {
                    if (c >= n && w->anorm[c - n] == 0) {
                        return RTI_QP_PRIMAL_INFEASIBLE;
                    }
                    viol = c < n ? viol : viol / w->anorm[c - n];
                    if (viol > best) {
                        best = viol;
                        kb = c;
                        sp = 1;
                    }
                }
            }
            if (hi < RTI_INF) {
                viol = v - hi;
                if (viol > st->tol_primal * rti_fmax(1, rti_fabs(hi))) {
                    if (c >= n && w->anorm[c - n] == 0) {
                        return RTI_QP_PRIMAL_INFEASIBLE;
                    }
                    viol = c < n ? viol : viol / w->anorm[c - n];
                    if (viol > best) {
                        best = viol;
                        kb = c;
                        sp = -1;
                    }
                }
            }
        }
        if (p < 0 && best > 0) {
            p = kb;
        }
        if (p < 0) {
            return RTI_QP_SOLVED;
        }
        rti_qp_bounds_of(w, p, lb, ub, lbA, ubA, &lo, &hi);
        bp = sp > 0 ? lo : -hi;
        tol = st->tol_primal * rti_fmax(1, rti_fabs(bp));
        up = 0;
        /* step loop: move z and the multipliers until p becomes active */
        for (;;) {
            if (*iter >= st->max_iter) {
                return RTI_QP_MAX_ITER;
            }
            q = w->nact;
            nrm2 = rti_qp_project(w, p, sp, w->tmp, d, w->y, &dd);
            dep = q >= n || nrm2 <= st->tol_dep * st->tol_dep * dd;
            rti_qp_rsolve(w, d, r);
            t1 = RTI_INF;
            kb = -1;
            for (k = 0; k < q; ++k) {
                rti_qp_bounds_of(w, w->act[k], lb, ub, lbA, ubA, &lo, &hi);
                if (r[k] > 0 && !rti_qp_is_eq(lo, hi)) {
                    t = w->u[k] / r[k];
                    if (t < t1) {
                        t1 = t;
                        kb = k;
                    }
                }
            }
            sv = (p < n ? w->z[p] : w->av[p - n]) * sp - bp;
            if (dep && sv > -tol) {
                /* dependent and (numerically) satisfied: skip it this solve */
                w->cstate[p] = 2;
                break;
            }
            t2 = dep ? RTI_INF : -sv / nrm2;
            if (t2 < 0) {
                t2 = 0;
            }
            if (!(t2 < RTI_INF)) {
                dep = 1; /* step overflows: numerically dependent */
                t2 = RTI_INF;
            }
            if (kb < 0 && dep) {
                return RTI_QP_PRIMAL_INFEASIBLE;
            }
            t = t2 < t1 ? t2 : t1;
            if (!dep) {
                for (i = 0; i < n; ++i) {
                    zdir[i] = w->y[i];
                }
                rti_qp_ltsolve(w, zdir);
                for (i = 0; i < n; ++i) {
                    w->z[i] += t * zdir[w->pinv[i]];
                }
            }
            for (k = 0; k < q; ++k) {
                w->u[k] -= t * r[k];
            }
            up += t;
            *iter += 1;
            if (!dep && t2 <= t1) {
                rti_qp_add_factor(w, p, sp, up, d, w->y, nrm2);
                break;
            }
            if (kb < 0) {
                return RTI_QP_NUMERICAL; /* NaN step: lost accuracy */
            }
            rti_qp_drop_factor(w, kb);
            if (!dep && p >= n) {
                rti_qp_row_values(w);
            }
        }
        if (!rti_is_finite(w->z[0])) {
            return RTI_QP_NUMERICAL;
        }
    }
}

/* Columns k0 .. k1-1 of L take the updates of the four columns c0..c3 (at j, a group
 * of the current panel) over rows k..nc-1 of column k:
 * (((ck - c0 l0) - c1 l1) - c2 l2) - c3 l3, the roundings of one column at a time with
 * a quarter of the passes over ck; zero multipliers skip the update. */
static void rti_qp_chol_update4(rti_real *L, rti_int n, rti_int nc, rti_int j, rti_int k0,
                                rti_int k1)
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
        for (i = k; i < nc; ++i) {
            ck[i] = ck[i] - c0[i] * l0 - c1[i] * l1 - c2[i] * l2 - c3[i] * l3;
        }
    }
}

/* Factors the coupled columns j0 .. j1-1 of L (a panel; all earlier panels' updates
 * applied): groups of four columns, each column taking the updates of its group's
 * earlier columns one by one, then the later columns of the panel the whole group's.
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
                for (i = t; i < nc; ++i) {
                    cj[i] -= ck[i] * lkj;
                }
            }
            s = cj[t];
            if (!(s > thr)) {
                return 1;
            }
            s = sqrt(s);
            cj[t] = s;
            s = 1 / s;
            w->dinv[t] = s;
            for (i = t + 1; i < nc; ++i) {
                cj[i] *= s;
            }
        }
        if (nb < 4) {
            return 2;
        }
        rti_qp_chol_update4(L, n, nc, j, j + 4, j1);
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
 * perm[p]; L column-major lower, from the lower triangle of H, its inverse diagonal
 * in dinv), left-looking by blocks of columns so the inner loops run down contiguous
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
            for (i = j; i < nc; ++i) {
                pi = perm[i];
                cj[i] = pi >= pj ? H[pi * n + pj] : H[pj * n + pi];
            }
            cj[j] += w->chol_eps;
        }
        st = 0;
        for (p = 0; p < b && st == 0; ++p) {
            rti_qp_chol_wait(w, p + 1);
#ifdef _OPENMP
#pragma omp atomic read seq_cst
#endif
            st = w->chol_status; /* set before done counted the failed block */
            for (q = p * RTI_QP_BLOCK; st == 0 && q < (p + 1) * RTI_QP_BLOCK; q += 4) {
                rti_qp_chol_update4(L, n, nc, q, j0, j1);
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
    rti_real s, *L = w->L;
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
        L[j + j * n] = s;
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
 * column of Q1 is again a unit vector.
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
    for (i = 0; i < q; ++i) {
        d[i] = Q[p + q - i + i * n] * v[p + q - i];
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
 * soft constraints, mostly at their bound 0). Returns 0 (nothing done) otherwise. */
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
    for (k = 0; k < q; ++k) {
        if (w->qlo[k] <= p && p <= w->qhi[k]) {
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

/* Rows r0 .. r1-1 of the rows' part: a reduced factorisation's rows over the variables
 * not fixed, gathered once (each solve reads them at least once, in the rows' values),
 * and the rows' norms. Reads only what rti_qp_factor_h left; disjoint row ranges may
 * run at the same time. */
static void rti_qp_rows_prepare(rti_qp_workspace *w, const rti_real *A, rti_int r0,
                                rti_int r1)
{
    rti_int n = w->n, nf = w->nf, i, c;
    const rti_real *a;
    for (i = r0; i < r1; ++i) {
        a = A + i * n;
        if (w->reduced) {
            rti_real *ar = w->Ar + i * nf;
            for (c = 0; c < nf; ++c) {
                ar[c] = a[w->fidx[c]];
            }
            w->anorm[i] = sqrt(rti_qp_dot(0, nf, ar, ar));
        } else {
            w->anorm[i] = sqrt(rti_qp_dot(0, n, a, a));
        }
    }
}

/* Vector i of the chain (the coupled bounds of the kept active set, from the last
 * internal position down): L^-1 e_p of its variable into column i of Q1. */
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
    if (st->threads > 1 && nchain >= 32 && !omp_in_parallel()) {
#pragma omp parallel for schedule(dynamic, 4) num_threads(st->threads)
        for (i = 0; i < nchain; ++i) {
            rti_qp_chain_vector(w, i, bside);
        }
    } else
#endif
    for (i = 0; i < nchain; ++i) {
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
        if (direct && rti_qp_bound_direct(w, c, s, w->Q + i * n)) {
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

rti_int rti_qp_solve(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                     const rti_real *ub, const rti_real *lbA, const rti_real *ubA)
{
    rti_int n = w->n, m = w->m, i, k, status, iter, done;
    rti_real ginf, dz, t;
    const rti_qp_settings *st = &w->settings;
    status = rti_qp_check_vectors(n, m, g, lb, ub, lbA, ubA);
    if (status != RTI_QP_SOLVED) {
        return status;
    }
    if (!w->factored) {
        return RTI_QP_NOT_FACTORED;
    }
    for (i = 0; i < n; ++i) {
        if (lb[i] > ub[i]) {
            return RTI_QP_PRIMAL_INFEASIBLE;
        }
    }
    for (i = 0; i < m; ++i) {
        if (lbA[i] > ubA[i]) {
            return RTI_QP_PRIMAL_INFEASIBLE;
        }
    }
    iter = 0;
    w->prox_iter = 0;
    if (w->need_full) { /* cold started after a reduced factorisation */
        status = rti_qp_factor_with(w, w->H, w->A, 0);
        if (status != RTI_QP_SOLVED) {
            return status;
        }
    }
    done = 0;
    for (k = 0; w->reduced && !done; ++k) {
        w->solver = RTI_QP_SOLVER_ACTIVE_SET;
        status = rti_qp_solve_reduced(w, g, lb, ub, lbA, ubA, &iter);
        done = status == RTI_QP_SOLVED;
        if (!done) {
            /* released bounds: the reduced factorisation without them (the other
             * members stay, a warm start); after too many rounds, or when the reduced
             * problem itself failed, the full factorisation from here */
            rti_qp_append_fixed(w);
            status = rti_qp_factor_with(w, w->H, w->A,
                                        status == RTI_QP_RELEASE && k < RTI_QP_MAX_RELEASE);
            if (status != RTI_QP_SOLVED) {
                return status;
            }
        }
    }
    if (done) {
        /* the reduced problem's answer is the full QP's */
    } else if (w->eps == 0) {
        w->solver = RTI_QP_SOLVER_ACTIVE_SET;
        status = rti_qp_inner(w, g, lb, ub, lbA, ubA, &iter);
    } else {
        w->solver = RTI_QP_SOLVER_PROXIMAL;
        ginf = 1;
        for (i = 0; i < n; ++i) {
            ginf = rti_fmax(ginf, rti_fabs(g[i]));
            w->zk[i] = w->have_z ? w->z[i] : 0;
        }
        status = RTI_QP_MAX_ITER;
        for (k = 0; k < st->max_prox_iter; ++k) {
            for (i = 0; i < n; ++i) {
                w->gk[i] = g[i] - w->eps * w->zk[i];
            }
            status = rti_qp_inner(w, w->gk, lb, ub, lbA, ubA, &iter);
            w->prox_iter = k + 1;
            if (status != RTI_QP_SOLVED) {
                break;
            }
            dz = 0;
            for (i = 0; i < n; ++i) {
                t = rti_fabs(w->z[i] - w->zk[i]);
                dz = rti_fmax(dz, t);
                w->zk[i] = w->z[i];
            }
            if (w->eps * dz <= st->tol_dual * ginf) {
                break;
            }
            status = RTI_QP_MAX_ITER;
        }
    }
    w->iter = iter;
    if (status == RTI_QP_SOLVED) {
        /* an active bound holds exactly: the factor's arithmetic leaves the variable
           within rounding of it, and how close depends on the compiler (contracted
           multiply-adds, say) */
        for (i = 0; i < w->nact; ++i) {
            k = w->act[i];
            if (k < n) {
                w->z[k] = w->side[i] > 0 ? lb[k] : ub[k];
            }
        }
    }
    for (i = 0; i < n + m; ++i) {
        w->lam[i] = 0;
    }
    for (i = 0; i < w->nact; ++i) {
        w->lam[w->act[i]] = -w->side[i] * w->u[i];
    }
    w->have_z = status == RTI_QP_SOLVED;
    return status;
}
