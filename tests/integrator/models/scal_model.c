#include "scal_model.h"
#include <math.h>
void scal_f(const scal_real *x, const scal_real *u, const scal_real *p, scal_real *xdot)
{
    (void)u;
    xdot[0] = p[0] * x[0] + sqrt(p[1]);
}
void scal_f_jac(const scal_real *x, const scal_real *u, const scal_real *p, scal_real *xdot,
                scal_real *dfdx, scal_real *dfdu, scal_real *dfdp)
{
    (void)u;
    (void)dfdu;
    xdot[0] = p[0] * x[0] + sqrt(p[1]);
    dfdx[0] = p[0];
    dfdp[0] = x[0];
    dfdp[1] = 0.5 / sqrt(p[1]);
}
