/* Explicit Runge-Kutta steps (RK4) over one shooting interval, with forward
 * sensitivities by differentiating the scheme (see irk_integrator.h):
 *   X_i = x + sum_{j<i} hA_ij K_j,          K_i = f(X_i)
 *   dX_i = S + sum_{j<i} hA_ij dK_j,       dK_i = J_i dX_i + (0 | df_i/du | df_i/dp)
 *   x += sum_i hb_i K_i,                   S += sum_i hb_i dK_i
 * which is the exact derivative of the discrete map. The unit defines rti_irk_hA
 * (s x s, row-major, strictly lower) and rti_irk_hb before this text. */
#include "irk_integrator.h"

#if defined(RTI_IRK_NX) && RTI_IRK_EXPLICIT

static rti_int rti_irk_run(rti_integrator *ws, rti_integrator_scratch *w, const rti_real *u,
                           const rti_real *p, rti_int sens)
{
    rti_int step, i, j, r, c, k;
    for (step = 0; step < RTI_IRK_STEPS; ++step) {
        rti_real *K = ws->K; /* stage slopes of this step (no warm start needed) */
        for (i = 0; i < RTI_IRK_STAGES; ++i) {
            rti_real *J = w->jx;
            for (r = 0; r < RTI_IRK_NX; ++r)
                w->xs[r] = w->x[r];
            for (j = 0; j < i; ++j) {
                const rti_real a = rti_irk_hA[i * RTI_IRK_STAGES + j];
                if (a != 0)
                    for (r = 0; r < RTI_IRK_NX; ++r)
                        w->xs[r] += a * K[j * RTI_IRK_NX + r];
            }
            if (!sens) {
                RTI_IRK_F(w->xs, u, p, K + i * RTI_IRK_NX);
                continue;
            }
            RTI_IRK_F_JAC(w->xs, u, p, K + i * RTI_IRK_NX, J, w->ju, w->jp);
            /* S, R (stage sensitivities dK_j) and dX are stored by rows of length nv */
            for (r = 0; r < RTI_IRK_NX; ++r) { /* dX_i = S + sum_j hA_ij dK_j */
                rti_real *dx = w->dX + RTI_IRK_NVR * r;
                const rti_real *sr = w->S + RTI_IRK_NVR * r;
                for (c = 0; c < RTI_IRK_NVR; ++c)
                    dx[c] = sr[c];
                for (j = 0; j < i; ++j) {
                    const rti_real a = rti_irk_hA[i * RTI_IRK_STAGES + j];
                    const rti_real *dk = w->R + RTI_IRK_NVR * (j * RTI_IRK_NX + r);
                    if (a != 0)
                        for (c = 0; c < RTI_IRK_NVR; ++c)
                            dx[c] += a * dk[c];
                }
            }
            for (r = 0; r < RTI_IRK_NX; ++r) { /* dK_i = J_i dX_i + df/d(u, p) */
                rti_real *dk = w->R + RTI_IRK_NVR * (i * RTI_IRK_NX + r);
                for (c = 0; c < RTI_IRK_NVR; ++c)
                    dk[c] = 0;
                for (k = 0; k < RTI_IRK_NX; ++k) {
                    const rti_real jrk = J[r + RTI_IRK_NX * k];
                    if (jrk != 0) {
                        const rti_real *dxk = w->dX + RTI_IRK_NVR * k;
                        for (c = 0; c < RTI_IRK_NVR; ++c)
                            dk[c] += jrk * dxk[c];
                    }
                }
                for (c = 0; c < RTI_IRK_NU; ++c) /* (ND = NX here: no quadrature split) */
                    dk[RTI_IRK_ND + c] += w->ju[r + RTI_IRK_NX * c];
                for (c = 0; c < RTI_IRK_NPS; ++c)
                    dk[RTI_IRK_ND + RTI_IRK_NU + c] += w->jp[r + RTI_IRK_NX * c];
            }
        }
        for (i = 0; i < RTI_IRK_STAGES; ++i) {
            const rti_real b = rti_irk_hb[i];
            for (r = 0; r < RTI_IRK_NX; ++r)
                w->x[r] += b * K[i * RTI_IRK_NX + r];
            if (sens)
                for (r = 0; r < RTI_IRK_NX; ++r)
                    for (c = 0; c < RTI_IRK_NVR; ++c)
                        w->S[RTI_IRK_NVR * r + c] +=
                            b * w->R[RTI_IRK_NVR * (i * RTI_IRK_NX + r) + c];
        }
    }
    ws->newton_step = 0;
    return RTI_IRK_OK;
}

#else
typedef int rti_irk_explicit_unused; /* ISO C forbids an empty translation unit */
#endif
