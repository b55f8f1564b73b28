/* Forward-mode dual numbers for the hand-written test models (C89): a value and
 * DUAL_N directional derivatives. The models are written once over the operations
 * below (T_ADD, ...) and compiled for double (f) and for duals (f and its Jacobians),
 * so their Jacobians are exact and share no code with the integrator. */
#ifndef DUAL_H
#define DUAL_H
#include <math.h>

#define DUAL_N 24
typedef struct { double v; double d[DUAL_N]; } dual;

static dual dual_c(double c) { dual r; int i; r.v = c; for (i = 0; i < DUAL_N; ++i) r.d[i] = 0; return r; }
static dual dual_var(double v, int k) { dual r = dual_c(v); if (k >= 0) r.d[k] = 1; return r; }
static dual dual_add(dual a, dual b) { int i; a.v += b.v; for (i = 0; i < DUAL_N; ++i) a.d[i] += b.d[i]; return a; }
static dual dual_sub(dual a, dual b) { int i; a.v -= b.v; for (i = 0; i < DUAL_N; ++i) a.d[i] -= b.d[i]; return a; }
static dual dual_mul(dual a, dual b) { dual r; int i; r.v = a.v * b.v; for (i = 0; i < DUAL_N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i]; return r; }
static dual dual_div(dual a, dual b) { dual r; int i; r.v = a.v / b.v; for (i = 0; i < DUAL_N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v; return r; }
static dual dual_scale(dual a, double k) { int i; a.v *= k; for (i = 0; i < DUAL_N; ++i) a.d[i] *= k; return a; }
static dual dual_addc(dual a, double k) { a.v += k; return a; }
static dual dual_chain(dual a, double v, double dv) { int i; a.v = v; for (i = 0; i < DUAL_N; ++i) a.d[i] *= dv; return a; }
static dual dual_sin(dual a) { return dual_chain(a, sin(a.v), cos(a.v)); }
static dual dual_cos(dual a) { return dual_chain(a, cos(a.v), -sin(a.v)); }
static dual dual_atan(dual a) { return dual_chain(a, atan(a.v), 1 / (1 + a.v * a.v)); }
static dual dual_sqrt(dual a) { double s = sqrt(a.v); return dual_chain(a, s, 0.5 / s); }
#endif
