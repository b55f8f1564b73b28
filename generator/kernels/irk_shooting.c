/* Public calls of the shooting integrator (see irk_integrator.h): input checks, the
 * copy of results, failure handling, and the multiple-shooting loop over intervals,
 * parallel with OpenMP. Needs rti_irk_run from irk_implicit.c or irk_explicit.c. */
#include "irk_integrator.h"

#ifdef RTI_IRK_NX

/* Clears a scratch; the Jacobians' structural zeros are never written by the model. */
static void rti_integrator_scratch_init(rti_integrator_scratch *w)
{
    rti_int i;
    for (i = 0; i < RTI_IRK_NX; ++i)
        w->x[i] = w->xs[i] = 0;
    for (i = 0; i < RTI_IRK_NX * RTI_IRK_NVR; ++i)
        w->S[i] = w->dX[i] = 0;
    for (i = 0; i < RTI_IRK_NS; ++i)
        w->g[i] = 0;
    for (i = 0; i < RTI_IRK_NSD; ++i)
        w->gd[i] = 0;
    for (i = 0; i < RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NX; ++i)
        w->jx[i] = 0;
    for (i = 0; i < RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NUD; ++i)
        w->ju[i] = 0;
    for (i = 0; i < RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NPD; ++i)
        w->jp[i] = 0;
    for (i = 0; i < RTI_IRK_NS * RTI_IRK_NVR; ++i)
        w->R[i] = 0;
}

RTI_IRK_API void rti_integrator_init(rti_integrator *ws)
{
    rti_int i;
    for (i = 0; i < RTI_IRK_STEPS * RTI_IRK_NS; ++i)
        ws->K[i] = 0;
    for (i = 0; i < RTI_IRK_NSD; ++i)
        ws->piv[i] = 0;
    for (i = 0; i < RTI_IRK_NM; ++i)
        ws->M[i] = 0;
    for (i = 0; i < (RTI_IRK_NQ > 0 ? RTI_IRK_STAGES * RTI_IRK_NQ * RTI_IRK_ND : 1); ++i)
        ws->jq[i] = 0;
#if !RTI_IRK_SHARED_SCRATCH
    rti_integrator_scratch_init(&ws->w);
#endif
    ws->warm = 0;
    ws->lu_valid = 0;
    ws->lu_block = 0;
    ws->status = RTI_IRK_OK;
    ws->newton_step = 0;
}

static rti_int rti_irk_all_finite(const rti_real *v, rti_int n)
{
    /* v - v is 0 for a finite v and NaN otherwise: summed in four independent lanes
       without a branch per entry, so that the loop vectorises (the outputs are checked
       on every interval, and they are finite but for a failure) */
    rti_int i, j;
    rti_real acc[4] = {0, 0, 0, 0}, a = 0;
    for (i = 0; i + 4 <= n; i += 4)
        for (j = 0; j < 4; ++j)
            acc[j] += v[i + j] - v[i + j];
    for (; i < n; ++i)
        a += v[i] - v[i];
    return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + a == 0;
}

/* One interval from ws's warm start, in the scratch w; writes the outputs only on
 * success. */
static rti_int rti_irk_interval(rti_integrator *ws, rti_integrator_scratch *w, const rti_real *x,
                                const rti_real *u, const rti_real *p, rti_real *x_next,
                                rti_real *A, rti_real *B, rti_real *P)
{
    rti_int i, status, sens = A != 0;
    if (x == 0 || x_next == 0 || (RTI_IRK_NU > 0 && u == 0) || (RTI_IRK_NP > 0 && p == 0) ||
        (sens && ((RTI_IRK_NU > 0 && B == 0) || (RTI_IRK_NPS > 0 && P == 0))))
        return ws->status = RTI_IRK_BAD_INPUT;
    if (!rti_irk_all_finite(x, RTI_IRK_NX) || !rti_irk_all_finite(u, RTI_IRK_NU) ||
        !rti_irk_all_finite(p, RTI_IRK_NP))
        return ws->status = RTI_IRK_BAD_INPUT;
    for (i = 0; i < RTI_IRK_NX; ++i)
        w->x[i] = x[i];
    if (sens) {
        for (i = 0; i < RTI_IRK_NX * RTI_IRK_NVR; ++i)
            w->S[i] = 0;
        for (i = 0; i < RTI_IRK_ND; ++i) /* [I 0 0], stored by rows */
            w->S[RTI_IRK_NVR * RTI_IRK_DYN(i) + i] = 1;
    }
    status = rti_irk_run(ws, w, u, p, sens);
    if (status == RTI_IRK_OK &&
        (!rti_irk_all_finite(w->x, RTI_IRK_NX) ||
         !rti_irk_all_finite(ws->K, RTI_IRK_STEPS * RTI_IRK_NS) ||
         (sens && !rti_irk_all_finite(w->S, RTI_IRK_NX * RTI_IRK_NVR))))
        status = RTI_IRK_NOT_FINITE;
    if (status != RTI_IRK_OK) {
        ws->warm = 0; /* never warm-start from a failed solve */
        ws->lu_valid = 0;
        return ws->status = status;
    }
    ws->warm = !RTI_IRK_EXPLICIT;
    for (i = 0; i < RTI_IRK_NX; ++i)
        x_next[i] = w->x[i];
    if (sens) {
        rti_int j; /* S by rows -> A, B, P column-major */
        for (i = 0; i < RTI_IRK_NX; ++i) {
            const rti_real *si = w->S + RTI_IRK_NVR * i;
            for (j = 0; j < RTI_IRK_ND; ++j)
                A[i + RTI_IRK_NX * RTI_IRK_DYN(j)] = si[j];
#if RTI_IRK_NQ > 0
            for (j = 0; j < RTI_IRK_NQ; ++j) /* a quadrature state's column: e_q */
                A[i + RTI_IRK_NX * rti_irk_quad[j]] = i == rti_irk_quad[j] ? 1 : 0;
#endif
            for (j = 0; j < RTI_IRK_NU; ++j)
                B[i + RTI_IRK_NX * j] = si[RTI_IRK_ND + j];
            for (j = 0; j < RTI_IRK_NPS; ++j)
                P[i + RTI_IRK_NX * j] = si[RTI_IRK_ND + RTI_IRK_NU + j];
        }
    }
    return ws->status = RTI_IRK_OK;
}

#if RTI_IRK_SINGLE_API
RTI_IRK_API rti_int rti_integrate(rti_integrator *ws, const rti_real *x, const rti_real *u,
                                  const rti_real *p, rti_real *x_next)
{
    return rti_irk_interval(ws, &ws->w, x, u, p, x_next, 0, 0, 0);
}

RTI_IRK_API rti_int rti_integrate_sens(rti_integrator *ws, const rti_real *x,
                                       const rti_real *u, const rti_real *p,
                                       rti_real *x_next, rti_real *A, rti_real *B,
                                       rti_real *P)
{
    if (A == 0)
        return ws->status = RTI_IRK_BAD_INPUT;
    return rti_irk_interval(ws, &ws->w, x, u, p, x_next, A, B, P);
}
#endif

RTI_IRK_API void rti_integrator_ms_init(rti_integrator_ms *ws)
{
    rti_int k;
    for (k = 0; k < RTI_IRK_N; ++k) {
        rti_integrator_init(&ws->iv[k]);
        ws->status[k] = RTI_IRK_OK;
    }
    ws->threads = 1;
}

#if RTI_IRK_SHIFT_API || RTI_IRK_WARM_COPY
/* What a call leaves for the next one to start from, copied from b to a: the stages,
 * the factorisation and whether they are valid. The rest of an interval's memory is
 * rewritten by every call before it is read (the Jacobians' structural zeros are the
 * same in every interval's). */
static void rti_integrator_copy_warm(rti_integrator *a, const rti_integrator *b)
{
    rti_int i;
    for (i = 0; i < RTI_IRK_STEPS * RTI_IRK_NS; ++i)
        a->K[i] = b->K[i];
    for (i = 0; i < RTI_IRK_NM; ++i)
        a->M[i] = b->M[i];
    for (i = 0; i < RTI_IRK_NSD; ++i)
        a->piv[i] = b->piv[i];
#if RTI_IRK_NQ > 0
    /* the quadrature rows of the stage Jacobians M was built from, which the
       quadrature states' Newton update takes */
    for (i = 0; i < RTI_IRK_STAGES * RTI_IRK_NQ * RTI_IRK_ND; ++i)
        a->jq[i] = b->jq[i];
#endif
    a->warm = b->warm;
    a->lu_valid = b->lu_valid;
    a->lu_block = b->lu_block;
}
#endif

#if RTI_IRK_SHIFT_API
RTI_IRK_API void rti_integrator_ms_shift(rti_integrator_ms *ws)
{
    rti_int k;
    for (k = 0; k + 1 < RTI_IRK_N; ++k)
        rti_integrator_copy_warm(&ws->iv[k], &ws->iv[k + 1]);
}
#endif

#if RTI_IRK_HORIZON_API
RTI_IRK_API rti_int rti_integrator_ms_set_threads(rti_integrator_ms *ws, rti_int threads)
{
    if (threads < 1)
        return RTI_IRK_BAD_INPUT;
    ws->threads = threads;
    return RTI_IRK_OK;
}

RTI_IRK_API rti_int rti_integrate_ms(rti_integrator_ms *ws, const rti_real *x,
                                     const rti_real *u, const rti_real *p, rti_real *x_next,
                                     rti_real *A, rti_real *B, rti_real *P)
{
    rti_int k;
    if (x == 0 || x_next == 0 || (RTI_IRK_NU > 0 && u == 0) || (RTI_IRK_NP > 0 && p == 0) ||
        (A != 0 && ((RTI_IRK_NU > 0 && B == 0) || (RTI_IRK_NPS > 0 && P == 0))))
        return RTI_IRK_BAD_INPUT;
#if defined(_OPENMP) && RTI_IRK_OPENMP
#pragma omp parallel for schedule(static) num_threads(ws->threads)
#endif
    for (k = 0; k < RTI_IRK_N; ++k) {
        /* pointers are offset only when the array has elements (u or p may be NULL) */
        ws->status[k] = rti_irk_interval(
            &ws->iv[k], &ws->iv[k].w, x + k * RTI_IRK_NX, RTI_IRK_NU > 0 ? u + k * RTI_IRK_NU : u,
            RTI_IRK_NP > 0 ? p + k * RTI_IRK_NP : p, x_next + k * RTI_IRK_NX,
            A != 0 ? A + k * RTI_IRK_NX * RTI_IRK_NX : A,
            A != 0 && RTI_IRK_NU > 0 ? B + k * RTI_IRK_NX * RTI_IRK_NU : B,
            A != 0 && RTI_IRK_NPS > 0 ? P + k * RTI_IRK_NX * RTI_IRK_NP : P);
    }
    for (k = 0; k < RTI_IRK_N; ++k)
        if (ws->status[k] != RTI_IRK_OK)
            return ws->status[k];
    return RTI_IRK_OK;
}
#endif

#if RTI_IRK_STATUS_STRING
RTI_IRK_API const char *rti_integrator_status_string(rti_int status)
{
    switch (status) {
    case RTI_IRK_OK: return "ok";
    case RTI_IRK_BAD_INPUT: return "bad input (NaN/Inf or a missing array)";
    case RTI_IRK_SINGULAR: return "singular Newton matrix";
    case RTI_IRK_NOT_FINITE: return "model returned NaN/Inf";
    default: return "unknown status";
    }
}
#endif

#else
typedef int rti_irk_shooting_unused; /* ISO C forbids an empty translation unit */
#endif
