#include "pend_model.h"
#include "dual.h"

void pend_f(const pend_real *X, const pend_real *U, const pend_real *PAR, pend_real *F)
#define T double
#define T_C(k) ((double)(k))
#define T_ADD(a, b) ((a) + (b))
#define T_SUB(a, b) ((a) - (b))
#define T_MUL(a, b) ((a) * (b))
#define T_DIV(a, b) ((a) / (b))
#define T_SCALE(a, k) ((a) * (k))
#define T_ADDC(a, k) ((a) + (k))
#define T_SIN sin
#define T_COS cos
#define T_ATAN atan
#define T_SQRT sqrt
#include "pend_body.inc"
#undef T
#undef T_C
#undef T_ADD
#undef T_SUB
#undef T_MUL
#undef T_DIV
#undef T_SCALE
#undef T_ADDC
#undef T_SIN
#undef T_COS
#undef T_ATAN
#undef T_SQRT

static void pend_eval_dual(const dual *X, const dual *U, const dual *PAR, dual *F)
#define T dual
#define T_C dual_c
#define T_ADD dual_add
#define T_SUB dual_sub
#define T_MUL dual_mul
#define T_DIV dual_div
#define T_SCALE dual_scale
#define T_ADDC dual_addc
#define T_SIN dual_sin
#define T_COS dual_cos
#define T_ATAN dual_atan
#define T_SQRT dual_sqrt
#include "pend_body.inc"

void pend_f_jac(const pend_real *x, const pend_real *u, const pend_real *p, pend_real *xdot,
               pend_real *dfdx, pend_real *dfdu, pend_real *dfdp)
{
    dual X[PEND_NX], U[PEND_NU], P[PEND_NP], F[PEND_NX];
    int i, j;
    for (i = 0; i < PEND_NX; ++i) X[i] = dual_var(x[i], i);
    U[0] = dual_var(u[0], PEND_NX);
    P[0] = dual_var(p[0], PEND_NX + 1);
    pend_eval_dual(X, U, P, F);
    for (i = 0; i < PEND_NX; ++i) {
        xdot[i] = F[i].v;
        for (j = 0; j < PEND_NX; ++j) dfdx[i + PEND_NX * j] = F[i].d[j];
        dfdu[i] = F[i].d[PEND_NX];
        dfdp[i] = F[i].d[PEND_NX + 1];
    }
}
