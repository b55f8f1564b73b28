#include "car_model.h"
#include "dual.h"

void car_f(const car_real *X, const car_real *U, const car_real *PAR, car_real *F)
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
#include "car_body.inc"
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

static void car_eval_dual(const dual *X, const dual *U, const dual *PAR, dual *F)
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
#include "car_body.inc"

void car_f_jac(const car_real *x, const car_real *u, const car_real *p, car_real *xdot,
               car_real *dfdx, car_real *dfdu, car_real *dfdp)
{
    dual X[CAR_NX], U[CAR_NU], P[CAR_NP], F[CAR_NX];
    int i, j;
    for (i = 0; i < CAR_NX; ++i) X[i] = dual_var(x[i], i);
    for (i = 0; i < CAR_NU; ++i) U[i] = dual_var(u[i], i < 6 ? CAR_NX + i : -1);
    P[0] = dual_var(p[0], CAR_NX + 6);
    car_eval_dual(X, U, P, F);
    for (i = 0; i < CAR_NX; ++i) {
        xdot[i] = F[i].v;
        for (j = 0; j < CAR_NX; ++j) dfdx[i + CAR_NX * j] = F[i].d[j];
        for (j = 0; j < 6; ++j) dfdu[i + CAR_NX * j] = F[i].d[CAR_NX + j];
        dfdp[i] = F[i].d[CAR_NX + 6];
    }
}
