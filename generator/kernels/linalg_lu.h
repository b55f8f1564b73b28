/* Small dense LU factorisation with partial pivoting, and solves with it.
 *
 * Matrices are dense, column-major, n x n with leading dimension n (a[i + n*j] is
 * row i, column j). The factorisation overwrites A by L (unit lower, below the
 * diagonal) and U (on and above it) of P A = L U; piv[k] is the row swapped with row k
 * at elimination step k. The functions take n as an argument; a generated unit calls
 * them with a compile-time constant n and static linkage (RTI_LINALG_API = static),
 * so the compiler specialises and unrolls them for the system's size. */
#ifndef RTI_LINALG_LU_H
#define RTI_LINALG_LU_H

#include "rti_types.h"

#ifndef RTI_LINALG_API
#define RTI_LINALG_API
#endif

/* Relative pivot threshold: a pivot of magnitude <= n * RTI_LU_EPS * max|A_ij| counts
 * as singular (so does a non-finite one, e.g. from a NaN in A). */
#ifndef RTI_LU_EPS
#define RTI_LU_EPS RTI_EPS
#endif

/* Factorises A in place. Returns 0; -1 when A holds a NaN or Inf (A untouched); or
 * k + 1 when elimination step k found no usable pivot (A singular to working
 * precision), A then partly factorised: in both failures it must not be used. */
RTI_LINALG_API rti_int rti_lu_factor(rti_int n, rti_real *a, rti_int *piv);

/* Solves A X = B for nrhs right-hand sides stored column-major in b (leading
 * dimension n), overwriting B by X. lu and piv come from a successful rti_lu_factor.
 * (A unit with straight-line code for its one-vector solves defines RTI_LU_OMIT_SOLVE.) */
#ifndef RTI_LU_OMIT_SOLVE
RTI_LINALG_API void rti_lu_solve(rti_int n, const rti_real *lu, const rti_int *piv,
                                 rti_real *b, rti_int nrhs);
#endif

/* The same with the right-hand sides stored by rows: b is n x nrhs row-major (row i
 * at b + i*nrhs), so every update runs along a row of constant length nrhs, which
 * vectorises well for many right-hand sides (sensitivities); zero multipliers of L and
 * U (structural zeros of a sparse matrix) are skipped. */
RTI_LINALG_API void rti_lu_solve_rows(rti_int n, const rti_real *lu, const rti_int *piv,
                                      rti_real *b, rti_int nrhs);

#endif
