/* Part of qp_dense.c (included there: one translation unit, so these helpers stay
 * static): the factor updates. The triangular solves with L and R, the products with
 * the implicit basis (no Q1 stored), the projection of a new normal on the basis of the
 * active set (Gram-Schmidt), appending a constraint to R (and Q1), dropping one (Givens
 * rotations of R and Q1). */

/* Column k of R: its rows 0 .. k-1 (the strict upper triangle; the diagonal is rdiag),
 * in L's array with leading dimension n (rti_qp_init) or packed, column after column
 * (rti_qp_init_in_h); the step from column k to column k + 1. */
static rti_real *rti_qp_rcol(const rti_qp_workspace *w, rti_int k)
{
    return w->R + (w->rpacked ? k * (k - 1) / 2 : k * w->n);
}

static rti_int rti_qp_rstep(const rti_qp_workspace *w, rti_int k)
{
    return w->rpacked ? k : w->n;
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

/* sum of a[idx[i]] b[i] over i in [0, n): rti_qp_dot of the gathered a, the same sums
 * in the same order (a reduced factorisation's rows read in place, without a copy) */
static rti_real rti_qp_dot_gather(rti_int n, const rti_real *a, const rti_int *idx,
                                  const rti_real *b)
{
    rti_int i;
    rti_real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (i = 0; i + 3 < n; i += 4) {
        s0 += a[idx[i]] * b[i];
        s1 += a[idx[i + 1]] * b[i + 1];
        s2 += a[idx[i + 2]] * b[i + 2];
        s3 += a[idx[i + 3]] * b[i + 3];
    }
    for (; i < n; ++i) {
        s0 += a[idx[i]] * b[i];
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

/* r = R^-1 d (q x q upper triangular, its columns as rti_qp_rcol says) */
static void rti_qp_rsolve(const rti_qp_workspace *w, const rti_real *d, rti_real *r)
{
    rti_int q = w->nact, i, k;
    const rti_real *rk;
    rti_real t;
    for (i = q - 1; i >= 0; --i) {
        t = d[i];
        rk = rti_qp_rcol(w, i + 1);
        for (k = i + 1; k < q; ++k) {
            t -= rk[i] * r[k];
            rk += rti_qp_rstep(w, k);
        }
        r[i] = t / w->rdiag[i];
    }
}

/* The normal of active member k (a bound's or a row's, with its side's sign, over the
 * variables not fixed in a reduced factorisation) in the internal order: its dot
 * product with x, and x += alpha times it; the smallest position it touches. */
static rti_real rti_qp_normal_dot(const rti_qp_workspace *w, rti_int k, const rti_real *x)
{
    rti_int n = w->n, c = w->act[k], i, j;
    const rti_real *a;
    const rti_int *pinv = w->pinv;
    rti_real s0 = 0, s1 = 0;
    if (c < n) {
        return w->side[k] * x[pinv[c]];
    }
    a = w->A + (c - n) * n;
    if (w->reduced) {
        for (i = 0; i < w->nf; ++i) {
            j = w->fidx[i];
            s0 += a[j] * x[pinv[j]];
        }
        return w->side[k] * s0;
    }
    for (i = 0; i + 1 < n; i += 2) {
        s0 += a[i] * x[pinv[i]];
        s1 += a[i + 1] * x[pinv[i + 1]];
    }
    if (i < n) {
        s0 += a[i] * x[pinv[i]];
    }
    return w->side[k] * (s0 + s1);
}

static rti_int rti_qp_normal_axpy(const rti_qp_workspace *w, rti_int k, rti_real alpha,
                                  rti_real *x)
{
    rti_int n = w->n, c = w->act[k], i, j, lo = n;
    const rti_real *a;
    const rti_int *pinv = w->pinv;
    alpha *= w->side[k];
    if (c < n) {
        x[pinv[c]] += alpha;
        return pinv[c];
    }
    a = w->A + (c - n) * n;
    for (i = 0; i < (w->reduced ? w->nf : n); ++i) {
        j = w->reduced ? w->fidx[i] : i;
        if (a[j] != 0) {
            x[pinv[j]] += alpha * a[j];
            lo = pinv[j] < lo ? pinv[j] : lo;
        }
    }
    return lo;
}

/* The basis of the active set, Q1 = L^-1 N R^-1 (N the active normals, L^-1 N = Q1 R),
 * is never formed: its products are a solve with L and the normals' products. d = Q1' x
 * = R^-T N' L^-T x (scratch: w->s1). */
static void rti_qp_q1t(const rti_qp_workspace *w, const rti_real *x, rti_real *d)
{
    rti_int n = w->n, q = w->nact, i, k;
    rti_real *y = w->s1, t;
    const rti_real *rk;
    for (i = 0; i < n; ++i) {
        y[i] = x[i];
    }
    rti_qp_ltsolve(w, y);
    for (k = 0; k < q; ++k) {
        t = rti_qp_normal_dot(w, k, y);
        rk = rti_qp_rcol(w, k);
        for (i = 0; i < k; ++i) {
            t -= rk[i] * d[i];
        }
        d[k] = t / w->rdiag[k];
    }
}

/* x -= Q1 y = L^-1 N R^-1 y; y is overwritten (by R^-1 y; scratch: w->s1) */
static void rti_qp_q1_sub(const rti_qp_workspace *w, rti_real *y, rti_real *x)
{
    rti_int n = w->n, q = w->nact, i, k, lo = n, l;
    rti_real *v = w->s1;
    rti_qp_rsolve(w, y, y);
    for (i = 0; i < n; ++i) {
        v[i] = 0;
    }
    for (k = 0; k < q; ++k) {
        if (y[k] != 0) {
            l = rti_qp_normal_axpy(w, k, y[k], v);
            lo = l < lo ? l : lo;
        }
    }
    if (lo == n) {
        return;
    }
    rti_qp_lsolve(w, lo, v);
    for (i = lo; i < n; ++i) {
        x[i] -= v[i];
    }
}

/* The Gram-Schmidt passes of rti_qp_project against the implicit basis (no Q1 stored):
 * d += Q1' t, t -= Q1 d', repeated once when it cancels; returns |t|^2. */
static rti_real rti_qp_project_implicit(rti_qp_workspace *w, rti_real *t, rti_real *d,
                                        rti_real vv)
{
    rti_int n = w->n, q = w->nact, i, k, pass, changed;
    rti_real tt = vv, *e = w->s2;
    for (pass = 0; pass < 2 && q > 0; ++pass) {
        rti_qp_q1t(w, t, e);
        changed = 0;
        for (k = 0; k < q; ++k) {
            d[k] += e[k];
            changed |= e[k] != 0;
        }
        if (!changed) {
            break;
        }
        rti_qp_q1_sub(w, e, t);
        tt = 0;
        for (i = 0; i < n; ++i) {
            tt += t[i] * t[i];
        }
        if (tt > 0.5 * vv) { /* see rti_qp_project */
            break;
        }
        vv = tt;
    }
    return tt;
}

/* Projection of the normal of constraint c on side s: v = L^-1 n_c (|v|^2 in *dd),
 * d[0..q) = Q1' v and t = v - Q1 d (Gram-Schmidt against Q1, or against the implicit
 * basis without one, repeated once when it cancels);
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
        a = w->A + (c - n) * n;
        lo = n;
        for (i = 0; i < w->nf; ++i) {
            const rti_real ai = a[w->fidx[i]];
            if (ai != 0) {
                k = pinv[w->fidx[i]];
                v[k] = s * ai;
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
    w->tlo = lo;
    w->thi = hi;
    if (!w->Q) {
        return rti_qp_project_implicit(w, t, d, vv);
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
 * rti_qp_project, nrm2 = |t|^2 > 0: Q1 gains t / |t| (when stored), R gains column
 * [d; |t|] */
static void rti_qp_add_factor(rti_qp_workspace *w, rti_int c, rti_int s, rti_real mu,
                              const rti_real *d, const rti_real *t, rti_real nrm2)
{
    rti_int n = w->n, q = w->nact, k;
    rti_real *Rc = rti_qp_rcol(w, q);
    rti_real h = sqrt(nrm2), hinv = 1 / h;
    for (k = 0; w->Q && k < n; ++k) {
        w->Q[q * n + k] = t[k] * hinv;
    }
    for (k = 0; k < q; ++k) {
        Rc[k] = d[k];
    }
    w->rdiag[q] = h;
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
 * columns of Q1 alike when it is stored (the last one leaves the basis) */
static void rti_qp_drop_factor(rti_qp_workspace *w, rti_int k)
{
    rti_int n = w->n, q = w->nact, i, j, l, lo, hi;
    rti_real *J = w->Q, *ri, *ri1, *rl;
    rti_real cc, ss, h, xny, t1, t2;
    w->cstate[w->act[k]] = 0;
    for (i = k; i < q - 1; ++i) {
        w->act[i] = w->act[i + 1];
        w->side[i] = w->side[i + 1];
        w->u[i] = w->u[i + 1];
        ri = rti_qp_rcol(w, i);
        ri1 = rti_qp_rcol(w, i + 1); /* packed: ri + i, ahead of what is copied */
        for (j = 0; j < i; ++j) {
            ri[j] = ri1[j];
        }
        w->rdiag[i] = ri1[i];
        w->rsub[i] = w->rdiag[i + 1]; /* below the diagonal: R is Hessenberg from k on */
    }
    ri = rti_qp_rcol(w, q - 1);
    for (j = 0; j < q - 1; ++j) {
        ri[j] = 0;
    }
    w->rdiag[q - 1] = 0;
    q -= 1;
    w->nact = q;
    for (j = k; j < q; ++j) {
        cc = w->rdiag[j];
        ss = w->rsub[j];
        if (ss == 0) {
            continue;
        }
        h = rti_qp_hypot(cc, ss);
        cc /= h;
        ss /= h;
        w->rsub[j] = 0;
        if (cc < 0) {
            w->rdiag[j] = -h;
            cc = -cc;
            ss = -ss;
        } else {
            w->rdiag[j] = h;
        }
        xny = ss / (1 + cc);
        rl = rti_qp_rcol(w, j + 1);
        if (j + 1 < q) { /* row j + 1 of column j + 1: its diagonal; later, above it */
            t1 = rl[j];
            t2 = w->rdiag[j + 1];
            rl[j] = t1 * cc + t2 * ss;
            w->rdiag[j + 1] = xny * (t1 + rl[j]) - t2;
        }
        for (l = j + 2; l < q; ++l) {
            rl += rti_qp_rstep(w, l - 1);
            t1 = rl[j];
            t2 = rl[j + 1];
            rl[j] = t1 * cc + t2 * ss;
            rl[j + 1] = xny * (t1 + rl[j]) - t2;
        }
        if (!J) {
            continue;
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
