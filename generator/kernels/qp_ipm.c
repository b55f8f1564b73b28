/* Dense primal-dual interior-point QP solver; see qp_ipm.h. */
#include <math.h>
#include "rti_types.h"
#include "qp_ipm.h"

rti_int rti_qp_ipm_init(rti_qp_ipm_workspace *w, rti_int n, rti_int m, rti_real *rbuf)
{
    rti_real *p = rbuf;
    rti_int nc = n + m;
    if (n < 1 || m < 0 || rbuf == 0) {
        return RTI_QP_BAD_INPUT;
    }
    w->n = n;
    w->m = m;
    w->settings.max_iter = 200;
    w->settings.tol = RTI_QP_IPM_TOL;
    w->settings.reg = RTI_QP_IPM_REG;
    w->iter = 0;
    w->M = p; p += n * n;
    w->W = p; p += n * n;
    w->S = p; p += n * n;
    w->z = p; p += n;
    w->rd = p; p += n;
    w->dz = p; p += n;
    w->r1 = p; p += n;
    w->dz2 = p; p += n;
    w->lam = p; p += nc;
    w->slo = p; p += nc;
    w->shi = p; p += nc;
    w->llo = p; p += nc;
    w->lhi = p; p += nc;
    w->y = p; p += nc;
    w->dslo = p; p += nc;
    w->dshi = p; p += nc;
    w->dllo = p; p += nc;
    w->dlhi = p; p += nc;
    w->dy = p; p += nc;
    w->cz = p; p += nc;
    w->t1 = p; p += nc;
    w->t2 = p;
    return RTI_QP_SOLVED;
}

/* value of constraint c (e_c or row c - n of A) at x */
static rti_real rti_qp_ipm_cval(rti_int n, const rti_real *A, rti_int c, const rti_real *x)
{
    rti_int j;
    rti_real t = 0;
    const rti_real *a;
    if (c < n) {
        return x[c];
    }
    a = A + (c - n) * n;
    for (j = 0; j < n; ++j) {
        t += a[j] * x[j];
    }
    return t;
}

/* v += alpha * (normal of constraint c) */
static void rti_qp_ipm_caxpy(rti_int n, const rti_real *A, rti_int c, rti_real alpha,
                             rti_real *v)
{
    rti_int j;
    const rti_real *a;
    if (c < n) {
        v[c] += alpha;
        return;
    }
    a = A + (c - n) * n;
    for (j = 0; j < n; ++j) {
        v[j] += alpha * a[j];
    }
}

/* in-place Cholesky of the k x k row-major matrix X (lower part used); 1 on failure */
static rti_int rti_qp_ipm_chol(rti_int k, rti_real *X)
{
    rti_int i, j, l;
    rti_real s;
    for (j = 0; j < k; ++j) {
        s = X[j * k + j];
        for (l = 0; l < j; ++l) {
            s -= X[j * k + l] * X[j * k + l];
        }
        if (!(s > 0) || !rti_is_finite(s)) {
            return 1;
        }
        X[j * k + j] = sqrt(s);
        for (i = j + 1; i < k; ++i) {
            s = X[i * k + j];
            for (l = 0; l < j; ++l) {
                s -= X[i * k + l] * X[j * k + l];
            }
            X[i * k + j] = s / X[j * k + j];
        }
    }
    return 0;
}

/* x = (L L')^-1 x, L the lower Cholesky factor in X (k x k) */
static void rti_qp_ipm_cholsolve(rti_int k, const rti_real *X, rti_real *x)
{
    rti_int i, l;
    rti_real s;
    for (i = 0; i < k; ++i) {
        s = x[i];
        for (l = 0; l < i; ++l) {
            s -= X[i * k + l] * x[l];
        }
        x[i] = s / X[i * k + i];
    }
    for (i = k - 1; i >= 0; --i) {
        s = x[i];
        for (l = i + 1; l < k; ++l) {
            s -= X[l * k + i] * x[l];
        }
        x[i] = s / X[i * k + i];
    }
}

/* side flags of constraint c: 1 lower slack, 2 upper slack, 4 equality */
static rti_int rti_qp_ipm_kind(rti_int n, rti_int c, const rti_real *lb, const rti_real *ub,
                               const rti_real *lbA, const rti_real *ubA, rti_real *lo,
                               rti_real *hi)
{
    rti_int k = 0;
    *lo = c < n ? lb[c] : lbA[c - n];
    *hi = c < n ? ub[c] : ubA[c - n];
    if (*lo == *hi && *lo > -RTI_INF && *hi < RTI_INF) {
        return 4;
    }
    if (*lo > -RTI_INF) {
        k |= 1;
    }
    if (*hi < RTI_INF) {
        k |= 2;
    }
    return k;
}

/* Newton direction for the complementarity right-hand sides t1 (lower), t2 (upper):
 * dz, dy, ds, dl. The factors of M (in w->M) and S (w->S, me x me) are ready. */
static void rti_qp_ipm_direction(rti_qp_ipm_workspace *w, const rti_real *A,
                                 const rti_real *lb, const rti_real *ub,
                                 const rti_real *lbA, const rti_real *ubA, rti_int me)
{
    rti_int n = w->n, nc = n + w->m, c, i, k, kind;
    rti_real lo, hi, rp, v;
    for (i = 0; i < n; ++i) {
        w->r1[i] = -w->rd[i];
    }
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        if (kind & 1) {
            rp = w->cz[c] - w->slo[c] - lo;
            rti_qp_ipm_caxpy(n, A, c, (w->t1[c] - w->llo[c] * rp) / w->slo[c], w->r1);
        }
        if (kind & 2) {
            rp = -w->cz[c] - w->shi[c] + hi;
            rti_qp_ipm_caxpy(n, A, c, -(w->t2[c] - w->lhi[c] * rp) / w->shi[c], w->r1);
        }
    }
    for (i = 0; i < n; ++i) {
        w->dz[i] = w->r1[i];
    }
    if (me > 0) {
        rti_qp_ipm_cholsolve(n, w->M, w->dz);
        k = 0;
        for (c = 0; c < nc; ++c) {
            if (rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi) == 4) {
                w->dy[k] = rti_qp_ipm_cval(n, A, c, w->dz) + w->cz[c] - lo;
                ++k;
            }
        }
        rti_qp_ipm_cholsolve(me, w->S, w->dy);
        for (i = 0; i < n; ++i) {
            w->dz[i] = w->r1[i];
        }
        k = 0;
        for (c = 0; c < nc; ++c) {
            if (rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi) == 4) {
                rti_qp_ipm_caxpy(n, A, c, -w->dy[k], w->dz);
                w->dy[k] = -w->dy[k];
                ++k;
            }
        }
    }
    rti_qp_ipm_cholsolve(n, w->M, w->dz);
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        if (kind & 3) {
            v = rti_qp_ipm_cval(n, A, c, w->dz);
        } else {
            v = 0;
        }
        if (kind & 1) {
            rp = w->cz[c] - w->slo[c] - lo;
            w->dslo[c] = v + rp;
            w->dllo[c] = (w->t1[c] - w->llo[c] * w->dslo[c]) / w->slo[c];
        }
        if (kind & 2) {
            rp = -w->cz[c] - w->shi[c] + hi;
            w->dshi[c] = -v + rp;
            w->dlhi[c] = (w->t2[c] - w->lhi[c] * w->dshi[c]) / w->shi[c];
        }
    }
}

/* largest alpha in (0, 1] keeping s + alpha ds, l + alpha dl nonnegative (times frac) */
static rti_real rti_qp_ipm_step(const rti_qp_ipm_workspace *w, const rti_real *lb,
                                const rti_real *ub, const rti_real *lbA,
                                const rti_real *ubA, rti_real frac)
{
    rti_int n = w->n, nc = n + w->m, c, kind;
    rti_real a = 1, lo, hi;
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        if (kind & 1) {
            if (w->dslo[c] < 0) a = rti_fmin(a, -frac * w->slo[c] / w->dslo[c]);
            if (w->dllo[c] < 0) a = rti_fmin(a, -frac * w->llo[c] / w->dllo[c]);
        }
        if (kind & 2) {
            if (w->dshi[c] < 0) a = rti_fmin(a, -frac * w->shi[c] / w->dshi[c]);
            if (w->dlhi[c] < 0) a = rti_fmin(a, -frac * w->lhi[c] / w->dlhi[c]);
        }
    }
    return a;
}

rti_int rti_qp_ipm_solve(rti_qp_ipm_workspace *w, const rti_real *H, const rti_real *g,
                         const rti_real *A, const rti_real *lb, const rti_real *ub,
                         const rti_real *lbA, const rti_real *ubA)
{
    rti_int n = w->n, m = w->m, nc = n + m, c, i, j, k, l, kind, me, np, it;
    rti_real lo, hi, hmax, rho, gnorm, bnorm, mu, muaff, sigma, alpha, t, d, rdn, rpn, obj;
    rti_real *M = w->M;
    const rti_real delta = RTI_QP_IPM_DELTA;
    if (rti_qp_check_vectors(n, m, g, lb, ub, lbA, ubA) != RTI_QP_SOLVED ||
        rti_qp_check_finite_lower(n, H) != RTI_QP_SOLVED ||
        (m > 0 && rti_qp_check_finite(m * n, A) != RTI_QP_SOLVED)) {
        return RTI_QP_BAD_INPUT;
    }
    me = 0;
    np = 0;
    bnorm = 1;
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        if (lo > hi) {
            return RTI_QP_PRIMAL_INFEASIBLE;
        }
        me += kind == 4;
        np += (kind & 1) + ((kind & 2) >> 1);
        if (lo > -RTI_INF) bnorm = rti_fmax(bnorm, rti_fabs(lo));
        if (hi < RTI_INF) bnorm = rti_fmax(bnorm, rti_fabs(hi));
    }
    if (me > n) {
        return RTI_QP_NUMERICAL;
    }
    hmax = 0;
    for (i = 0; i < n; ++i) {
        hmax = rti_fmax(hmax, rti_fabs(H[i * n + i]));
    }
    rho = w->settings.reg * rti_fmax(1, hmax);
    gnorm = 1;
    for (i = 0; i < n; ++i) {
        gnorm = rti_fmax(gnorm, rti_fabs(g[i]));
        w->z[i] = 0;
    }
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        w->slo[c] = w->shi[c] = w->llo[c] = w->lhi[c] = w->y[c] = 0;
        w->dslo[c] = w->dshi[c] = w->dllo[c] = w->dlhi[c] = 0;
        if (kind & 1) {
            w->slo[c] = rti_fmax(1, -lo);
            w->llo[c] = 1;
        }
        if (kind & 2) {
            w->shi[c] = rti_fmax(1, hi);
            w->lhi[c] = 1;
        }
    }
    for (it = 0; it < w->settings.max_iter; ++it) {
        w->iter = it;
        /* residuals */
        for (c = 0; c < nc; ++c) {
            w->cz[c] = rti_qp_ipm_cval(n, A, c, w->z);
        }
        obj = 0;
        for (i = 0; i < n; ++i) {
            t = 0;
            for (j = 0; j <= i; ++j) { /* H's lower triangle (row-major) only */
                t += H[i * n + j] * w->z[j];
            }
            for (; j < n; ++j) {
                t += H[j * n + i] * w->z[j];
            }
            obj += w->z[i] * (0.5 * t + g[i]);
            w->rd[i] = t + g[i];
        }
        mu = 0;
        rpn = 0;
        k = 0;
        for (c = 0; c < nc; ++c) {
            kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
            if (kind & 1) {
                rti_qp_ipm_caxpy(n, A, c, -w->llo[c], w->rd);
                mu += w->slo[c] * w->llo[c];
                rpn = rti_fmax(rpn, rti_fabs(w->cz[c] - w->slo[c] - lo));
            }
            if (kind & 2) {
                rti_qp_ipm_caxpy(n, A, c, w->lhi[c], w->rd);
                mu += w->shi[c] * w->lhi[c];
                rpn = rti_fmax(rpn, rti_fabs(-w->cz[c] - w->shi[c] + hi));
            }
            if (kind == 4) {
                rti_qp_ipm_caxpy(n, A, c, -w->y[k], w->rd);
                rpn = rti_fmax(rpn, rti_fabs(w->cz[c] - lo));
                ++k;
            }
        }
        rdn = 0;
        for (i = 0; i < n; ++i) {
            rdn = rti_fmax(rdn, rti_fabs(w->rd[i]));
        }
        if (!rti_is_finite(rdn) || !rti_is_finite(rpn) || !rti_is_finite(mu)) {
            return RTI_QP_NUMERICAL;
        }
        if (rdn <= w->settings.tol * gnorm && rpn <= w->settings.tol * bnorm &&
            mu <= w->settings.tol * rti_fmax(1, rti_fabs(obj))) {
            break;
        }
        mu = np > 0 ? mu / np : 0;
        /* M = H + rho I + C' D C, then its Cholesky factor */
        for (i = 0; i < n; ++i) {
            for (j = 0; j <= i; ++j) {
                M[i * n + j] = M[j * n + i] = H[i * n + j];
            }
        }
        for (i = 0; i < n; ++i) {
            M[i * n + i] += rho;
        }
        for (c = 0; c < nc; ++c) {
            kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
            d = 0;
            if (kind & 1) d += w->llo[c] / w->slo[c];
            if (kind & 2) d += w->lhi[c] / w->shi[c];
            if (d == 0) {
                continue;
            }
            if (c < n) {
                M[c * n + c] += d;
            } else {
                const rti_real *a = A + (c - n) * n;
                for (i = 0; i < n; ++i) {
                    if (a[i] != 0) {
                        t = d * a[i];
                        for (j = 0; j <= i; ++j) {
                            M[i * n + j] += t * a[j];
                        }
                    }
                }
            }
        }
        for (i = 0; i < n; ++i) {
            for (j = i + 1; j < n; ++j) {
                M[i * n + j] = M[j * n + i];
            }
        }
        if (rti_qp_ipm_chol(n, M)) {
            return RTI_QP_NUMERICAL;
        }
        /* Schur complement of the equalities: S = (L^-1 E')' (L^-1 E') + delta I */
        if (me > 0) {
            k = 0;
            for (c = 0; c < nc; ++c) {
                if (rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi) != 4) {
                    continue;
                }
                for (i = 0; i < n; ++i) {
                    w->dz2[i] = 0;
                }
                rti_qp_ipm_caxpy(n, A, c, 1, w->dz2);
                for (i = 0; i < n; ++i) {
                    t = w->dz2[i];
                    for (l = 0; l < i; ++l) {
                        t -= M[i * n + l] * w->W[l * me + k];
                    }
                    w->W[i * me + k] = t / M[i * n + i];
                }
                ++k;
            }
            for (k = 0; k < me; ++k) {
                for (l = 0; l <= k; ++l) {
                    t = 0;
                    for (i = 0; i < n; ++i) {
                        t += w->W[i * me + k] * w->W[i * me + l];
                    }
                    w->S[k * me + l] = t;
                    w->S[l * me + k] = t;
                }
                w->S[k * me + k] += delta * rti_fmax(1, w->S[k * me + k]);
            }
            if (rti_qp_ipm_chol(me, w->S)) {
                return RTI_QP_NUMERICAL;
            }
        }
        /* predictor */
        for (c = 0; c < nc; ++c) {
            w->t1[c] = -w->slo[c] * w->llo[c];
            w->t2[c] = -w->shi[c] * w->lhi[c];
        }
        rti_qp_ipm_direction(w, A, lb, ub, lbA, ubA, me);
        alpha = rti_qp_ipm_step(w, lb, ub, lbA, ubA, 1);
        muaff = 0;
        for (c = 0; c < nc; ++c) {
            kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
            if (kind & 1) muaff += (w->slo[c] + alpha * w->dslo[c]) * (w->llo[c] + alpha * w->dllo[c]);
            if (kind & 2) muaff += (w->shi[c] + alpha * w->dshi[c]) * (w->lhi[c] + alpha * w->dlhi[c]);
        }
        muaff = np > 0 ? muaff / np : 0;
        sigma = mu > 0 ? muaff / mu : 0;
        sigma = sigma * sigma * sigma;
        /* corrector */
        for (c = 0; c < nc; ++c) {
            w->t1[c] = -w->slo[c] * w->llo[c] - w->dslo[c] * w->dllo[c] + sigma * mu;
            w->t2[c] = -w->shi[c] * w->lhi[c] - w->dshi[c] * w->dlhi[c] + sigma * mu;
        }
        rti_qp_ipm_direction(w, A, lb, ub, lbA, ubA, me);
        alpha = rti_qp_ipm_step(w, lb, ub, lbA, ubA, 0.995);
        for (i = 0; i < n; ++i) {
            w->z[i] += alpha * w->dz[i];
        }
        k = 0;
        for (c = 0; c < nc; ++c) {
            kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
            if (kind & 1) {
                w->slo[c] += alpha * w->dslo[c];
                w->llo[c] += alpha * w->dllo[c];
            }
            if (kind & 2) {
                w->shi[c] += alpha * w->dshi[c];
                w->lhi[c] += alpha * w->dlhi[c];
            }
            if (kind == 4) {
                w->y[k] += alpha * w->dy[k];
                ++k;
            }
        }
    }
    w->iter = it;
    k = 0;
    for (c = 0; c < nc; ++c) {
        kind = rti_qp_ipm_kind(n, c, lb, ub, lbA, ubA, &lo, &hi);
        w->lam[c] = w->lhi[c] - w->llo[c];
        if (kind == 4) {
            w->lam[c] = -w->y[k];
            ++k;
        }
    }
    return it < w->settings.max_iter ? RTI_QP_SOLVED : RTI_QP_MAX_ITER;
}
