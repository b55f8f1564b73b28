/* Hand-written stand-in of a generated model header (docs/generated_c.md): the
 * vehicle of shared/VEHICLE.md, spatial (independent variable s in metres). */
#ifndef CAR_MODEL_H
#define CAR_MODEL_H
#ifdef __cplusplus
extern "C" {
#endif
typedef double car_real;
typedef int car_int;
#define CAR_NX 15
#define CAR_NU 8
#define CAR_NP 1
void car_f(const car_real *x, const car_real *u, const car_real *p, car_real *xdot);
void car_f_jac(const car_real *x, const car_real *u, const car_real *p, car_real *xdot,
               car_real *dfdx, car_real *dfdu, car_real *dfdp);
#ifdef __cplusplus
}
#endif
#endif
