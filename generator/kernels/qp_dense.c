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

/* The workspace in rbuf, ibuf (and h, rp: see rti_qp_init_in_h; 0: L and R in rbuf;
 * basis 0: no Q1, rti_qp_init_no_basis). */
static rti_int rti_qp_lay_out(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                              rti_int *ibuf, rti_real *h, rti_real *rp, rti_int basis)
{
    rti_int i;
    rti_real *p = rbuf;
    if (n < 1 || m < 0 || rbuf == 0 || ibuf == 0) {
        return RTI_QP_BAD_INPUT;
    }
    w->n = n;
    w->m = m;
    rti_qp_default_settings(&w->settings);
    if (h) {
        w->L = h; /* the strict lower triangle, which H leaves free */
        w->Q = 0; /* not stored: the implicit basis */
        if (basis) {
            w->Q = p; p += n * n;
        }
        w->R = rp; /* packed */
        w->rpacked = 1;
    } else {
        w->L = p; p += n * n;
        w->Q = p; p += n * n;
        w->R = w->L; /* R's strict upper triangle in L's, which the factor leaves alone */
        w->rpacked = 0;
    }
    w->rdiag = p; p += n;
    w->rsub = p; p += n;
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
    w->s1 = p; p += n;
    w->s2 = p; p += n;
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
    w->zf = p;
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

rti_int rti_qp_init(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                    rti_int *ibuf)
{
    return rti_qp_lay_out(w, n, m, rbuf, ibuf, 0, 0, 1);
}

rti_int rti_qp_init_in_h(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                         rti_int *ibuf, rti_real *h, rti_real *rp)
{
    return h == 0 || rp == 0 ? RTI_QP_BAD_INPUT : rti_qp_lay_out(w, n, m, rbuf, ibuf, h, rp, 1);
}

rti_int rti_qp_init_no_basis(rti_qp_workspace *w, rti_int n, rti_int m, rti_real *rbuf,
                             rti_int *ibuf, rti_real *h, rti_real *rp)
{
    return h == 0 || rp == 0 ? RTI_QP_BAD_INPUT : rti_qp_lay_out(w, n, m, rbuf, ibuf, h, rp, 0);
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
#include "qp_dense/qp_factor_update.c" /* solves with L, R; add, drop */
#include "qp_dense/qp_active_set.c"    /* dual active-set iteration */
#include "qp_dense/qp_cholesky.c"      /* blocked Cholesky, its team */
#include "qp_dense/qp_factor.c"        /* factor of H and the rows */
#include "qp_dense/qp_reduced.c"       /* the solve with fixed bounds */

static rti_int rti_qp_solve_from(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                                 const rti_real *ub, const rti_real *lbA,
                                 const rti_real *ubA)
{
    rti_int n = w->n, m = w->m, i, k, status, iter, done, capped;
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
    done = capped = 0;
    for (k = 0; w->reduced && !done && !capped; ++k) {
        w->solver = RTI_QP_SOLVER_ACTIVE_SET;
        status = rti_qp_solve_reduced(w, g, lb, ub, lbA, ubA, &iter);
        done = status == RTI_QP_SOLVED;
        capped = status == RTI_QP_MAX_ITER;
        if (capped) {
            /* the cap: the reduced problem's iterate (its fixed bounds held) is the
             * last one, and no factorisation of H follows it in this solve (a bounded
             * feedback); the fixed bounds stay in the active set's view */
            rti_qp_append_fixed(w);
        } else if (!done) {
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
    if (done || capped) {
        /* the reduced problem's answer is the full QP's (or the cap's last iterate) */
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

/* The solve from the kept active set. Without a stored Q1 a failure that rounding can
 * cause (a step judged dependent, a NaN step) is tried once more from a cold start: the
 * warm start's steps, whose products with the implicit basis drift with the condition of
 * L, are then not in its answer; a QP that is infeasible is found so again. */
rti_int rti_qp_solve(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                     const rti_real *ub, const rti_real *lbA, const rti_real *ubA)
{
    rti_int status = rti_qp_solve_from(w, g, lb, ub, lbA, ubA), iter;
    if (!w->Q && w->factored && w->nact > 0 &&
        (status == RTI_QP_PRIMAL_INFEASIBLE || status == RTI_QP_NUMERICAL)) {
        iter = w->iter;
        rti_qp_cold_start(w);
        status = rti_qp_solve_from(w, g, lb, ub, lbA, ubA);
        w->iter += iter;
    }
    return status;
}
