/* Scalar types and C89 stand-ins shared by all kernels (prefix rti_, replaced by the
 * generator with the solver's own prefix). */
#ifndef RTI_TYPES_H
#define RTI_TYPES_H

#include <math.h>

#ifdef RTI_SINGLE
typedef float rti_real;
#define RTI_INF 3.0e38f
#define RTI_EPS 1.1920929e-07f
#else
typedef double rti_real;
#define RTI_INF 1.0e300
#define RTI_EPS 2.220446049250313e-16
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
