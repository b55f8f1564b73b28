/* Scalar test model x' = p0*x + sqrt(p1) (no controls): p0 = 2/h makes the implicit
 * midpoint's Newton matrix singular, p1 < 0 makes the model return NaN. */
#ifndef SCAL_MODEL_H
#define SCAL_MODEL_H
#ifdef __cplusplus
extern "C" {
#endif
typedef double scal_real;
typedef int scal_int;
#define SCAL_NX 1
#define SCAL_NU 0
#define SCAL_NP 2
void scal_f(const scal_real *x, const scal_real *u, const scal_real *p, scal_real *xdot);
void scal_f_jac(const scal_real *x, const scal_real *u, const scal_real *p, scal_real *xdot,
                scal_real *dfdx, scal_real *dfdu, scal_real *dfdp);
#ifdef __cplusplus
}
#endif
#endif
