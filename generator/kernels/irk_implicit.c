/* Implicit Runge-Kutta steps (Gauss-Legendre, Radau IIA) over one shooting interval,
 * with forward sensitivities by the implicit function theorem (see irk_integrator.h).
 *
 * Unknowns of a step are the stage slopes K_i (i < s), stage states
 * X_i = x + sum_j hA_ij K_j, residual G_i = K_i - f(X_i). Newton matrix (s*nx square,
 * block (i, j) = delta_ij I - hA_ij J_i with J_i = df/dx(X_i)). Per step:
 *   - Newton: iteration 0 evaluates f and J at the current stage guesses and factorises
 *     M, except after a sensitivity step, whose factorisation (at the previous step's
 *     converged stages) is reused; the other iterations evaluate f only.
 *   - sensitivities: f, J, df/du, df/dp at the converged stages, M factorised, and
 *     M dK = [J_i dx + (0 | df_i/du | df_i/dp)]_i solved for all nx+nu+np columns;
 *     then S += sum_i hb_i dK_i.
 *   - x += sum_i hb_i K_i.
 * The unit defines rti_irk_hA (s x s, row-major) and rti_irk_hb before this text. */
#include "irk_integrator.h"
#include "linalg_lu.h"

#if defined(RTI_IRK_NX) && !RTI_IRK_EXPLICIT

/* The LU the Newton iterations use: of one n x n block for two stages (the block
 * elimination below), of the whole system otherwise; the unit's straight-line code for
 * its size when it has it (RTI_IRK_LU_FIXED: all three functions, RTI_IRK_LU_SOLVE_FIXED:
 * the solve of one vector; emit/lu_fixed_size), else the loops of linalg_lu.c. The
 * two-stage methods fall back to the whole system (the loops) when a block is singular.
 * Solves by rows have RTI_IRK_NVR right-hand sides. */
#define RTI_IRK_LU_N (RTI_IRK_STAGES == 2 ? RTI_IRK_ND : RTI_IRK_NSD)
#if RTI_IRK_LU_FIXED
#define rti_irk_lu_factor(a, piv) rti_lu_factor_fixed(a, piv)
#define rti_irk_lu_solve_rows(lu, piv, b) rti_lu_solve_rows_fixed(lu, piv, b)
#else
#define rti_irk_lu_factor(a, piv) rti_lu_factor(RTI_IRK_LU_N, a, piv)
#define rti_irk_lu_solve_rows(lu, piv, b) rti_lu_solve_rows(RTI_IRK_LU_N, lu, piv, b, RTI_IRK_NVR)
#endif
#if RTI_IRK_LU_SOLVE_FIXED
#define rti_irk_lu_solve(lu, piv, x) rti_lu_solve_fixed(lu, piv, x)
#else
#define rti_irk_lu_solve(lu, piv, x) rti_lu_solve(RTI_IRK_LU_N, lu, piv, x, 1)
#endif
#if RTI_IRK_STAGES == 2
/* The block E of the two-stage elimination is only factored to be inverted (E X = I by
 * rows): with its own straight-line LU for J's pattern (RTI_IRK_E_LU_FIXED) the rows of
 * X are ND long; else E goes through the block LU above, rows padded to RTI_IRK_NVR. */
#if RTI_IRK_E_LU_FIXED
#define RTI_IRK_EROW RTI_IRK_ND
#define rti_irk_e_lu_factor(a, piv) rti_lu_factor_e(a, piv)
#define rti_irk_e_lu_solve_rows(lu, piv, b) rti_lu_solve_rows_e(lu, piv, b)
#else
#define RTI_IRK_EROW RTI_IRK_NVR
#define rti_irk_e_lu_factor rti_irk_lu_factor
#define rti_irk_e_lu_solve_rows rti_irk_lu_solve_rows
#endif
#define rti_irk_full_lu_factor(a, piv) rti_lu_factor(RTI_IRK_NSD, a, piv)
#define rti_irk_full_lu_solve(lu, piv, x) rti_lu_solve(RTI_IRK_NSD, lu, piv, x, 1)
#define rti_irk_full_lu_solve_rows(lu, piv, b) rti_lu_solve_rows(RTI_IRK_NSD, lu, piv, b, RTI_IRK_NVR)
#else
#define rti_irk_full_lu_factor rti_irk_lu_factor
#define rti_irk_full_lu_solve rti_irk_lu_solve
#define rti_irk_full_lu_solve_rows rti_irk_lu_solve_rows
#endif

/* xs = x + sum_j hA_ij K_j */
static void rti_irk_stage_state(const rti_real *x, const rti_real *K, rti_int i,
                                rti_real *xs)
{
    rti_int j, r;
    for (r = 0; r < RTI_IRK_NX; ++r)
        xs[r] = x[r];
    for (j = 0; j < RTI_IRK_STAGES; ++j) {
        const rti_real a = rti_irk_hA[i * RTI_IRK_STAGES + j];
        const rti_real *kj = K + j * RTI_IRK_NX;
        for (r = 0; r < RTI_IRK_NX; ++r)
            xs[r] += a * kj[r];
    }
}

#if RTI_IRK_STAGES == 2
/* Two stages: the Newton system in the stage increments Z = (hA x I) dK,
 *   W Z = R,  W = [a11 I - J1, a12 I; a21 I, a22 I - J2],  a = (hA)^-1 (rti_irk_hAi),
 * since M = W (hA x I). The off-diagonal blocks are multiples of I, so block
 * elimination costs little: E = a11 I - J1 is factorised and inverted, and the Schur
 * complement C = a22 I - J2 - a12 a21 E^-1 factorised: two n x n factorisations and an
 * inverse instead of one 2n x 2n factorisation (half the work), and each solve takes
 * three n x n products or solves instead of the 2n x 2n one's four. Without pivoting
 * between the blocks this needs E well conditioned; it is where the step is: for
 * Gauss-Legendre E = (3/h) (I - (h/3) J1), an implicit Euler matrix, which a stiff
 * stable J1 makes only better. C is singular exactly when M is; a singular E sends the
 * factorisation back to M as it is. Layout of ws->M: E^-1 (by rows), then the LU of
 * C, then E's own LU (scratch); ws->piv: E's row swaps, then C's. */
#define RTI_IRK_ND2 (RTI_IRK_ND * RTI_IRK_ND)

static rti_int rti_irk_factor_block2(rti_integrator *ws, rti_integrator_scratch *w)
{
    rti_real *Ei = ws->M, *C = ws->M + RTI_IRK_ND2, *E = ws->M + 2 * RTI_IRK_ND2;
    const rti_real *J1 = w->jx, *J2 = J1 + RTI_IRK_NX * RTI_IRK_NX;
    const rti_real a12a21 = rti_irk_hAi[1] * rti_irk_hAi[2];
    rti_int r, c, st;
    for (c = 0; c < RTI_IRK_ND; ++c) {
        const rti_int jc = RTI_IRK_NX * RTI_IRK_DYN(c);
        for (r = 0; r < RTI_IRK_ND; ++r) {
            E[r + RTI_IRK_ND * c] = -J1[RTI_IRK_DYN(r) + jc];
            C[r + RTI_IRK_ND * c] = -J2[RTI_IRK_DYN(r) + jc];
        }
        E[c + RTI_IRK_ND * c] += rti_irk_hAi[0];
        C[c + RTI_IRK_ND * c] += rti_irk_hAi[3];
    }
    if ((st = rti_irk_e_lu_factor(E, ws->piv)) != 0)
        return st;
    /* E X = I by rows, RTI_IRK_EROW long (ND with E's own LU; else padded to NVR, the
       block LU's solve by rows), in the scratch w->dX */
    for (r = 0; r < RTI_IRK_ND * RTI_IRK_EROW; ++r)
        w->dX[r] = 0;
    for (r = 0; r < RTI_IRK_ND; ++r)
        w->dX[RTI_IRK_EROW * r + r] = 1;
    rti_irk_e_lu_solve_rows(E, ws->piv, w->dX);
    for (r = 0; r < RTI_IRK_ND; ++r)
        for (c = 0; c < RTI_IRK_ND; ++c) {
            const rti_real x = w->dX[RTI_IRK_EROW * r + c];
            Ei[RTI_IRK_ND * r + c] = x;
            C[r + RTI_IRK_ND * c] -= a12a21 * x;
        }
    return rti_irk_lu_factor(C, ws->piv + RTI_IRK_ND);
}

/* Y = beta E^-1 X (keep 0), or Y + beta E^-1 X (keep 1), for n x ncol blocks stored
 * by rows (row i at + ld * i; Y and X apart). Four rows of X per pass over a row of
 * Y, as rti_lu_solve_rows. */
static void rti_irk_einv_rows(const rti_real *Ei, const rti_real *X, rti_real *Y,
                              rti_int keep, rti_real beta, rti_int ld, rti_int ncol)
{
    rti_int i, k, c;
    for (i = 0; i < RTI_IRK_ND; ++i) {
        const rti_real *e = Ei + RTI_IRK_ND * i; /* row i of E^-1 */
        rti_real *y = Y + ld * i;
        if (!keep)
            for (c = 0; c < ncol; ++c)
                y[c] = 0;
        for (k = 0; k + 4 <= RTI_IRK_ND; k += 4) {
            const rti_real m0 = beta * e[k], m1 = beta * e[k + 1], m2 = beta * e[k + 2],
                           m3 = beta * e[k + 3];
            const rti_real *x0 = X + ld * k, *x1 = x0 + ld, *x2 = x1 + ld, *x3 = x2 + ld;
            for (c = 0; c < ncol; ++c)
                y[c] = y[c] + m0 * x0[c] + m1 * x1[c] + m2 * x2[c] + m3 * x3[c];
        }
        for (; k < RTI_IRK_ND; ++k) {
            const rti_real m = beta * e[k], *x = X + ld * k;
            for (c = 0; c < ncol; ++c)
                y[c] += m * x[c];
        }
    }
}

/* M dK = R for ncol columns stored by rows (row r at R + ld * r; ncol = ld = 1: a
 * vector, else ncol = ld = RTI_IRK_NVR), overwriting R by dK, from the block form
 * (scratch: w->dX). */
static void rti_irk_solve_block2(const rti_integrator *ws, rti_integrator_scratch *w, rti_real *R,
                                 rti_int ld, rti_int ncol)
{
    const rti_real *Ei = ws->M, *C = ws->M + RTI_IRK_ND2;
    rti_real *R1 = R, *R2 = R + ld * RTI_IRK_ND, *T = w->dX;
    rti_int i, c;
    rti_irk_einv_rows(Ei, R1, T, 0, 1, ld, ncol);                  /* T = E^-1 R1 */
    for (i = 0; i < RTI_IRK_ND; ++i)                               /* R2 -= a21 T */
        for (c = 0; c < ncol; ++c)
            R2[ld * i + c] -= rti_irk_hAi[2] * T[ld * i + c];
    if (ld == 1) /* Z2 (a vector: the column solve, so that the row solve's only
                    right-hand side count is the sensitivities') */
        rti_irk_lu_solve(C, ws->piv + RTI_IRK_ND, R2);
    else
        rti_irk_lu_solve_rows(C, ws->piv + RTI_IRK_ND, R2);
    for (i = 0; i < ld * RTI_IRK_ND; ++i)
        R1[i] = T[i];
    rti_irk_einv_rows(Ei, R2, R1, 1, -rti_irk_hAi[1], ld, ncol);   /* Z1 = T - a12 E^-1 Z2 */
    for (i = 0; i < RTI_IRK_ND; ++i)                               /* dK = (a x I) Z */
        for (c = 0; c < ncol; ++c) {
            const rti_real z1 = R1[ld * i + c], z2 = R2[ld * i + c];
            R1[ld * i + c] = rti_irk_hAi[0] * z1 + rti_irk_hAi[1] * z2;
            R2[ld * i + c] = rti_irk_hAi[2] * z1 + rti_irk_hAi[3] * z2;
        }
}
#endif

/* M = I - [hA_ij J_i] over the Newton system's states (rti_irk_dyn) from the stage
 * Jacobians in w->jx (their quadrature rows kept with M, in ws->jq), then factorised;
 * a NaN/Inf from the model gives RTI_IRK_NOT_FINITE, a singular M RTI_IRK_SINGULAR. */
static rti_int rti_irk_factor_newton_matrix(rti_integrator *ws, rti_integrator_scratch *w)
{
    rti_int i, j, r, c;
#if RTI_IRK_NQ > 0
    for (i = 0; i < RTI_IRK_STAGES; ++i)
        for (r = 0; r < RTI_IRK_NQ; ++r)
            for (c = 0; c < RTI_IRK_ND; ++c)
                ws->jq[(i * RTI_IRK_NQ + r) * RTI_IRK_ND + c] =
                    w->jx[i * RTI_IRK_NX * RTI_IRK_NX + rti_irk_quad[r] + RTI_IRK_NX * rti_irk_dyn[c]];
#endif
#if RTI_IRK_STAGES == 2
    i = rti_irk_factor_block2(ws, w);
    ws->lu_block = i == 0;
    if (i <= 0) {
        ws->lu_valid = i == 0;
        return i == 0 ? RTI_IRK_OK : RTI_IRK_NOT_FINITE;
    }
    /* E or C singular: M itself decides (C singular means M is) */
#endif
    for (j = 0; j < RTI_IRK_STAGES; ++j)
        for (c = 0; c < RTI_IRK_ND; ++c) {
            rti_real *col = ws->M + RTI_IRK_NSD * (j * RTI_IRK_ND + c);
            for (i = 0; i < RTI_IRK_STAGES; ++i) {
                const rti_real a = rti_irk_hA[i * RTI_IRK_STAGES + j];
                const rti_real *jic = w->jx + RTI_IRK_NX * (i * RTI_IRK_NX + rti_irk_dyn[c]);
                for (r = 0; r < RTI_IRK_ND; ++r)
                    col[i * RTI_IRK_ND + r] = -a * jic[rti_irk_dyn[r]];
            }
            col[j * RTI_IRK_ND + c] += 1;
        }
    i = rti_irk_full_lu_factor(ws->M, ws->piv);
    ws->lu_valid = i == 0;
    return i == 0 ? RTI_IRK_OK : i < 0 ? RTI_IRK_NOT_FINITE : RTI_IRK_SINGULAR;
}

#if RTI_IRK_NQ > 0
/* The quadrature rows of the full Newton system, M_QQ = I and M_QD = -[hA_ij J_i^QD]
 * (J_i^QD in jq, as rti_integrator keeps it)
 * (no component of f depends on a quadrature state): dK_i^Q = rhs_i^Q +
 * sum_j hA_ij J_i^QD dK_j^D, for ncol columns of rows at stride ld (row (i, q) of the
 * quadrature part at rq + ld * (i * NQ + q), row (j, d) of the Newton system's at
 * rd + ld * (j * ND + d)). */
static void rti_irk_quadrature_rows(const rti_real *jq, const rti_real *rd, rti_real *rq,
                                    rti_int ld, rti_int ncol)
{
    rti_int i, j, q, d, c;
    for (i = 0; i < RTI_IRK_STAGES; ++i) {
        for (q = 0; q < RTI_IRK_NQ; ++q) {
            rti_real *row = rq + ld * (i * RTI_IRK_NQ + q);
            const rti_real *J = jq + (i * RTI_IRK_NQ + q) * RTI_IRK_ND;
            for (j = 0; j < RTI_IRK_STAGES; ++j)
                for (d = 0; d < RTI_IRK_ND; ++d) {
                    const rti_real m = rti_irk_hA[i * RTI_IRK_STAGES + j] * J[d];
                    const rti_real *src = rd + ld * (j * RTI_IRK_ND + d);
                    if (m != 0)
                        for (c = 0; c < ncol; ++c)
                            row[c] += m * src[c];
                }
        }
    }
}
#endif

/* f and its Jacobians at every stage: values into w->g, Jacobians into w->jx/ju/jp. */
static void rti_irk_stage_jacobians(rti_integrator_scratch *w, const rti_real *K,
                                    const rti_real *u, const rti_real *p)
{
    rti_int i;
    for (i = 0; i < RTI_IRK_STAGES; ++i) {
        rti_irk_stage_state(w->x, K, i, w->xs);
        RTI_IRK_F_JAC(w->xs, u, p, w->g + i * RTI_IRK_NX,
                      w->jx + i * RTI_IRK_NX * RTI_IRK_NX,
                      w->ju + i * RTI_IRK_NX * RTI_IRK_NUD,
                      w->jp + i * RTI_IRK_NX * RTI_IRK_NPD);
    }
}

/* The stage sensitivities dK = M^-1 [J_i S + (0 | ju_i | jp_i)] into w->R, and
 * S += sum_i hb_i dK_i. M holds the factorisation at the converged stages. R and S are
 * stored by rows (row r of S at S + r*nv), so the products with J and the solve run
 * along rows of constant length nv; the products are emitted for the model's sparsity
 * (rti_irk_sens_rhs, rti_irk_sens_accumulate: emit/sensitivity_products). */
static void rti_irk_sensitivities(rti_integrator *ws, rti_integrator_scratch *w,
                                  rti_int first_step)
{
    rti_irk_sens_rhs(w->jx, w, first_step);
#if RTI_IRK_STAGES == 2
    if (ws->lu_block)
        rti_irk_solve_block2(ws, w, w->R, RTI_IRK_NVR, RTI_IRK_NVR);
    else
#endif
        rti_irk_full_lu_solve_rows(ws->M, ws->piv, w->R);
#if RTI_IRK_NQ > 0
    rti_irk_quadrature_rows(ws->jq, w->R, w->R + RTI_IRK_NVR * RTI_IRK_NSD, RTI_IRK_NVR,
                            RTI_IRK_NVR);
#endif
    rti_irk_sens_accumulate(w);
}

/* Integrates w->x over the interval (and w->S with sens != 0; the caller set S to
 * [I 0 0], stored by rows), from and into ws's warm start. Returns RTI_IRK_OK,
 * _SINGULAR or _NOT_FINITE. */
static rti_int rti_irk_run(rti_integrator *ws, rti_integrator_scratch *w, const rti_real *u,
                           const rti_real *p, rti_int sens)
{
    rti_int step, it, i, r, status;
    rti_real step_max = 0;
    for (step = 0; step < RTI_IRK_STEPS; ++step) {
        rti_real *K = ws->K + step * RTI_IRK_NS;
        if (!ws->warm) /* cold start: K = 0, so the first Newton iteration is a
                          linearly implicit step from x (robust for stiff models, where
                          K = f(x) would put the stage states far off) */
            for (i = 0; i < RTI_IRK_NS; ++i)
                K[i] = 0;
        for (it = 0; it < RTI_IRK_NEWTON; ++it) {
            /* a fresh factorisation unless one at a nearby point is at hand: the
               previous step's (at its converged stages), or on a warm call the one
               the previous call left (RTI_IRK_REUSE_LU) */
            if (it == 0 && !(sens && step > 0) &&
                !(RTI_IRK_REUSE_LU && step == 0 && ws->warm && ws->lu_valid)) {
                rti_irk_stage_jacobians(w, K, u, p);
                if ((status = rti_irk_factor_newton_matrix(ws, w)) != RTI_IRK_OK)
                    return status;
            } else {
                for (i = 0; i < RTI_IRK_STAGES; ++i) {
                    rti_irk_stage_state(w->x, K, i, w->xs);
                    RTI_IRK_F(w->xs, u, p, w->g + i * RTI_IRK_NX);
                }
            }
            for (i = 0; i < RTI_IRK_NS; ++i) /* -G = f(X) - K */
                w->g[i] -= K[i];
            for (i = 0; i < RTI_IRK_STAGES; ++i) /* the Newton system's part */
                for (r = 0; r < RTI_IRK_ND; ++r)
                    w->gd[i * RTI_IRK_ND + r] = w->g[i * RTI_IRK_NX + rti_irk_dyn[r]];
#if RTI_IRK_STAGES == 2
            if (ws->lu_block)
                rti_irk_solve_block2(ws, w, w->gd, 1, 1);
            else
#endif
                rti_irk_full_lu_solve(ws->M, ws->piv, w->gd);
            step_max = 0;
            for (i = 0; i < RTI_IRK_STAGES; ++i)
                for (r = 0; r < RTI_IRK_ND; ++r) {
                    const rti_real d = w->gd[i * RTI_IRK_ND + r];
                    K[i * RTI_IRK_NX + rti_irk_dyn[r]] += d;
                    step_max = rti_fmax(step_max, rti_fabs(d));
                }
#if RTI_IRK_NQ > 0
            { /* the quadrature states' update: -G^Q and the coupling to dK^D */
                rti_real gq[RTI_IRK_STAGES * (RTI_IRK_NQ > 0 ? RTI_IRK_NQ : 1)];
                rti_int q;
                for (i = 0; i < RTI_IRK_STAGES; ++i)
                    for (q = 0; q < RTI_IRK_NQ; ++q)
                        gq[i * RTI_IRK_NQ + q] = w->g[i * RTI_IRK_NX + rti_irk_quad[q]];
                rti_irk_quadrature_rows(ws->jq, w->gd, gq, 1, 1);
                for (i = 0; i < RTI_IRK_STAGES; ++i)
                    for (q = 0; q < RTI_IRK_NQ; ++q) {
                        const rti_real d = gq[i * RTI_IRK_NQ + q];
                        K[i * RTI_IRK_NX + rti_irk_quad[q]] += d;
                        step_max = rti_fmax(step_max, rti_fabs(d));
                    }
            }
#endif
        }
        if (sens) {
            rti_irk_stage_jacobians(w, K, u, p);
            if ((status = rti_irk_factor_newton_matrix(ws, w)) != RTI_IRK_OK)
                return status;
            rti_irk_sensitivities(ws, w, step == 0);
        }
        for (i = 0; i < RTI_IRK_STAGES; ++i) {
            const rti_real b = rti_irk_hb[i];
            for (r = 0; r < RTI_IRK_NX; ++r)
                w->x[r] += b * K[i * RTI_IRK_NX + r];
        }
    }
    ws->newton_step = step_max;
    return RTI_IRK_OK;
}

#else
typedef int rti_irk_implicit_unused; /* ISO C forbids an empty translation unit */
#endif
