#pragma once
// Straight-line LU factorisation with partial pivoting, and its solves, for one matrix
// size fixed at generation (ACADO's way with small systems): the integrator's Newton
// matrix is 1 to 16 unknowns, where the loops of linalg_lu.c spend most of their
// instructions on loop control, zero tests and triangular bounds the compiler cannot
// unroll. Every index is a literal here.
//
// The arithmetic is that of linalg_lu.c's column-at-a-time elimination (its panels
// round the same way), entry for entry and in the same order, so factors, pivots,
// statuses and solutions are the same bits (up to the sign of a zero: the loops skip
// zero multipliers, this code subtracts their zero products). Emitted C (the tag
// "fixed" by default; another tag for a second matrix in the same unit):
//   static <p>_int <p>_lu_factor_<tag>(<p>_real *a, <p>_int *piv);
//   static void <p>_lu_solve_<tag>(const <p>_real *lu, const <p>_int *piv, <p>_real *x);
//   static void <p>_lu_solve_rows_<tag>(const <p>_real *lu, const <p>_int *piv, <p>_real *b);
// with the semantics of <p>_lu_factor(n, ...), <p>_lu_solve(n, ..., 1) and
// <p>_lu_solve_rows(n, ..., nrhs) (b by rows, nrhs entries each). The unit provides
// <p>_real, <p>_int, <p>_fabs, <p>_fmax, <p>_is_finite and <P>_LU_EPS (the
// type's epsilon: emit/c_number.hpp's constants).
#include <string>
#include <vector>

namespace rtigen::emit {

// Sizes the integrator emitter writes straight-line code for: the one-vector solve up
// to kFixedLuMaxSize unknowns; the factorisation (its text grows as n^3 / 3 statements)
// and the solve by rows up to kFixedLuFactorMaxSize, or up to kFixedLuMaxSize when
// the matrix's sparsity is known. A dense matrix above 8 unknowns does as well with
// the loops, which skip zero multipliers (measured: the vehicle's GL2 blocks, n = 14,
// 1 % more callgrind instructions straight-line; its GL1 Newton matrix, n = 14 with
// 140 of 196 entries structurally nonzero, 3.5 % fewer for the whole NMPC step).
constexpr int kFixedLuMaxSize = 16;
constexpr int kFixedLuFactorMaxSize = 8;

// Which of the functions: all three, the one-vector solve alone, or the factorisation
// and the solve by rows (a matrix only ever solved with many right-hand sides).
enum class LuParts { kAll, kSolve, kFactorAndRows };

// pattern: the matrix's structural nonzeros (n x n, column-major; empty: dense): while
// no row swap is needed only the factors' nonzeros are computed. Throws
// std::invalid_argument unless 1 <= n <= kFixedLuMaxSize, nrhs_rows >= 1 and pattern
// is empty or n x n.
std::string fixed_size_lu(const std::string& prefix, int n, int nrhs_rows,
                          LuParts parts = LuParts::kAll, const std::vector<bool>& pattern = {},
                          const std::string& tag = "fixed");

}  // namespace rtigen::emit
