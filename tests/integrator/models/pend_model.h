/* Hand-written stand-in of a generated model header: pendulum on a cart (DESIGN.md's
 * sketch) with the pole mass as an online parameter. */
#ifndef PEND_MODEL_H
#define PEND_MODEL_H
#ifdef __cplusplus
extern "C" {
#endif
typedef double pend_real;
typedef int pend_int;
#define PEND_NX 4
#define PEND_NU 1
#define PEND_NP 1
void pend_f(const pend_real *x, const pend_real *u, const pend_real *p, pend_real *xdot);
void pend_f_jac(const pend_real *x, const pend_real *u, const pend_real *p, pend_real *xdot,
                pend_real *dfdx, pend_real *dfdu, pend_real *dfdp);
#ifdef __cplusplus
}
#endif
#endif
