/* Scalar types and C89 stand-ins shared by all kernels (prefix rti_, replaced by the
 * generator with the solver's own prefix). */
#ifndef RTI_TYPES_H
#define RTI_TYPES_H

#include <math.h>

/* The kernels compiled on their own (rtigen-qp, the unit tests); generated units get
 * their type and these constants from the generator (emit/c_number.cpp, which holds the
 * same values: test_c_dialect compares them). */
#ifdef RTI_SINGLE
typedef float rti_real;
#define RTI_INF 3.0e38f /* larger: no bound */
#define RTI_EPS 1.1920929e-07f /* FLT_EPSILON */
#define RTI_LU_EPS RTI_EPS
#define RTI_QP_EPS_PROX 1.2e-05f /* proximal weight of the dual active set on a semidefinite H */
#define RTI_QP_TOL_PRIMAL 0.0001f /* QP: primal feasibility, relative to the bound */
#define RTI_QP_TOL_DUAL 3.8e-05f /* QP: dual feasibility of the proximal outer loop */
#define RTI_QP_TOL_DEP 1.4e-05f /* QP: a constraint linearly dependent on the active ones */
#define RTI_QP_TOL_SINGULAR 4.9e-06f /* QP: pivot of H's Cholesky factor, relative to max H */
#define RTI_QP_IPM_TOL 3.8e-05f /* interior point: KKT residual */
#define RTI_QP_IPM_REG 1.4e-05f /* interior point: primal regularisation */
#define RTI_QP_IPM_DELTA 4.9e-06f /* interior point: dual regularisation */
#define RTI_QR_TOL_DEP 1.8e-06f /* Householder QR: a column dependent on the earlier ones */
#define RTI_QP_HYPOT_SMALL 3.2e-19f /* hypot: below this a^2 + b^2 may underflow */
#define RTI_QP_TINY 1e-37f /* a positive lower bound of a scale */
#define RTI_QP_SCALING 1 /* 1: the NMPC's QP in unit-diagonal variables (nmpc_phases.c) */
#else
typedef double rti_real;
#define RTI_INF 1.0e300 /* larger: no bound */
#define RTI_EPS 2.220446049250313e-16 /* DBL_EPSILON */
#define RTI_LU_EPS RTI_EPS
#define RTI_QP_EPS_PROX 1e-06 /* proximal weight of the dual active set on a semidefinite H */
#define RTI_QP_TOL_PRIMAL 1e-09 /* QP: primal feasibility, relative to the bound */
#define RTI_QP_TOL_DUAL 1e-10 /* QP: dual feasibility of the proximal outer loop */
#define RTI_QP_TOL_DEP 1e-11 /* QP: a constraint linearly dependent on the active ones */
#define RTI_QP_TOL_SINGULAR 1e-12 /* QP: pivot of H's Cholesky factor, relative to max H */
#define RTI_QP_IPM_TOL 1e-10 /* interior point: KKT residual */
#define RTI_QP_IPM_REG 1e-11 /* interior point: primal regularisation */
#define RTI_QP_IPM_DELTA 1e-12 /* interior point: dual regularisation */
#define RTI_QR_TOL_DEP 1e-13 /* Householder QR: a column dependent on the earlier ones */
#define RTI_QP_HYPOT_SMALL 1e-150 /* hypot: below this a^2 + b^2 may underflow */
#define RTI_QP_TINY 1e-300 /* a positive lower bound of a scale */
#define RTI_QP_SCALING 0 /* 1: the NMPC's QP in unit-diagonal variables (nmpc_phases.c) */
#endif
typedef int rti_int;

#define rti_fmin(a, b) ((a) < (b) ? (a) : (b))
#define rti_fmax(a, b) ((a) > (b) ? (a) : (b))
/* fabs (C89) rather than a comparison: compilers emit one and-not of the sign bit, which
 * vectorises; the comparison form does not, for -0 */
#define rti_fabs(a) ((rti_real)fabs(a))
/* x != x is true only for NaN; x - x != 0 for NaN and +-Inf. No C99 isfinite in C89. */
#define rti_is_finite(x) (((x) - (x)) == 0)

#endif
