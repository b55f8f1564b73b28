/* Part of qp_dense.c (included there: one translation unit, so these helpers stay
 * static): the dual active-set iteration. The primal-dual point of an active set,
 * and rti_qp_inner, one warm-started dual active-set solve: drop the members whose
 * bound vanished or whose multiplier has the wrong sign, then add the most violated
 * constraint with its step loop until none is violated. */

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
            w->av[i] = rti_qp_dot_gather(w->nf, w->A + i * n, w->fidx, w->zf);
        }
        return;
    }
    for (i = 0; i < w->m; ++i) {
        a = w->A + i * n;
        w->av[i] = rti_qp_dot(0, n, a, w->z);
    }
}

/* The implicit basis's point refined (z in the internal order, d = yb + y1 on entry):
 * the active constraints' residual r = b - N' z, when any exceeds a tenth of the primal
 * tolerance, is taken out by the least-change step z += L^-T Q1 e, d += e with
 * e = R^-T r (then N' z = b up to the rounding of that step), at most twice: the
 * products with an implicit Q1 lose accuracy with the condition of L. */
static void rti_qp_refine_point(rti_qp_workspace *w, const rti_real *lb, const rti_real *ub,
                                const rti_real *lbA, const rti_real *ubA, rti_real *z)
{
    rti_int n = w->n, q = w->nact, i, k, round, big;
    const rti_real *ri;
    rti_real *e = w->s2, *c = w->r, t, lo, hi, b;
    for (round = 0; round < 2 && q > 0; ++round) {
        big = 0;
        for (k = 0; k < q; ++k) {
            rti_qp_bounds_of(w, w->act[k], lb, ub, lbA, ubA, &lo, &hi);
            b = w->side[k] > 0 ? lo : -hi;
            t = b - rti_qp_normal_dot(w, k, z);
            big |= rti_fabs(t) > 0.1 * w->settings.tol_primal * rti_fmax(1, rti_fabs(b));
            ri = rti_qp_rcol(w, k); /* e = R^-T r */
            for (i = 0; i < k; ++i) {
                t -= ri[i] * e[i];
            }
            e[k] = t / w->rdiag[k];
        }
        if (!big) {
            return;
        }
        for (k = 0; k < q; ++k) {
            w->d[k] += e[k];
            e[k] = -e[k];
        }
        for (i = 0; i < n; ++i) {
            c[i] = 0;
        }
        rti_qp_q1_sub(w, e, c); /* c = Q1 e */
        rti_qp_ltsolve(w, c);
        for (i = 0; i < n; ++i) {
            z[i] += c[i];
        }
    }
}

/* primal-dual point of the active set: with v = L^-1 g, y1 = Q1' v and yb = R^-T b,
 * z = L^-T (Q1 (yb + y1) - v) and u = R^-1 (yb + y1) (in the basis J = L^-T Q:
 * z = J [R^-T b; -J2' g], u = R^-1 (R^-T b + J1' g)); without a stored Q1 its
 * products are solves (rti_qp_q1t, rti_qp_q1_sub) */
static void rti_qp_active_point(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                                const rti_real *ub, const rti_real *lbA,
                                const rti_real *ubA)
{
    rti_int n = w->n, q = w->nact, i, k, pass, a0, a1;
    const rti_real *Q = w->Q, *ri, *col;
    rti_real *v = w->y, *yb = w->tmp, *z = w->zdir, *e = w->s2, t, lo, hi;
    for (i = 0; i < n; ++i) {
        v[w->pinv[i]] = g[i];
    }
    rti_qp_lsolve(w, 0, v);
    for (i = 0; i < q; ++i) {
        rti_qp_bounds_of(w, w->act[i], lb, ub, lbA, ubA, &lo, &hi);
        t = w->side[i] > 0 ? lo : -hi;
        ri = rti_qp_rcol(w, i);
        for (k = 0; k < i; ++k) {
            t -= ri[k] * yb[k];
        }
        yb[i] = t / w->rdiag[i];
    }
    /* z = -(v - Q1 y1), twice (the active rows see only its part in range Q1) */
    for (i = 0; i < n; ++i) {
        z[i] = -v[i];
    }
    for (k = 0; k < q; ++k) {
        w->d[k] = yb[k];
    }
    if (!Q) { /* the implicit basis, in one pass with Q1 yb (rti_qp_refine_point
                 takes out what its rounding leaves in the active rows) */
        if (q > 0) {
            rti_qp_q1t(w, z, e); /* e = Q1' z = -y1 */
            for (k = 0; k < q; ++k) {
                w->d[k] -= e[k];
                e[k] -= yb[k];
            }
            rti_qp_q1_sub(w, e, z); /* z -= Q1 e */
        }
        q = 0; /* the rest of the explicit basis's steps: none */
    }
    for (pass = 0; pass < 2 && q > 0; ++pass) {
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
    if (!Q) {
        rti_qp_refine_point(w, lb, ub, lbA, ubA, z);
    }
    for (i = 0; i < n; ++i) {
        w->z[i] = z[w->pinv[i]];
    }
    rti_qp_rsolve(w, w->d, w->u);
}

/* Whether an active constraint has drifted off its bound by more than a tenth of the
 * primal tolerance (the values at z: rti_qp_row_values before) */
static rti_int rti_qp_active_drifted(const rti_qp_workspace *w, const rti_real *lb,
                                     const rti_real *ub, const rti_real *lbA,
                                     const rti_real *ubA)
{
    rti_int k;
    rti_real lo, hi, b;
    for (k = 0; k < w->nact; ++k) {
        rti_qp_bounds_of(w, w->act[k], lb, ub, lbA, ubA, &lo, &hi);
        b = w->side[k] > 0 ? lo : hi;
        if (rti_fabs(rti_qp_value(w, w->act[k]) - b) >
            0.1 * w->settings.tol_primal * rti_fmax(1, rti_fabs(b))) {
            return 1;
        }
    }
    return 0;
}

/* one dual active-set solve with linear term g, warm started from the active set;
 * *iter counts active-set changes against the cap */
static rti_int rti_qp_inner(rti_qp_workspace *w, const rti_real *g, const rti_real *lb,
                            const rti_real *ub, const rti_real *lbA, const rti_real *ubA,
                            rti_int *iter)
{
    rti_int n = w->n, m = w->m, nc = n + m;
    rti_int i, k, c, p, sp, q, kb, dep, polished = 0;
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
        if (*iter >= st->max_iter) { /* z: the point of the active set as it is */
            return RTI_QP_MAX_ITER;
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
        if (p < 0 && !w->Q && !polished && rti_qp_active_drifted(w, lb, ub, lbA, ubA)) {
            /* the implicit basis's steps drift with the condition of L: the point of
               the final active set afresh (refined), then its check again */
            polished = 1;
            rti_qp_active_point(w, g, lb, ub, lbA, ubA);
            continue;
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
