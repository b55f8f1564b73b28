#pragma once
// The condensing's dense products C = A B (or C += A B) for the sizes of one solver,
// emitted as register-tiled kernels: C is cut into tiles of at most 8 rows and 8
// entries (15 rows: 8 + 7 by one column; 6 rows: 6 by 1; 2 rows: 2 by 4; 1 row: 1 by
// 8), each tile's sums scalar locals, unrolled, through one loop over the inner
// dimension with the sizes as literals. A compiler keeps such locals in registers
// whether it vectorises or not (gcc -O2, arm-none-eabi-gcc for a Cortex-M without
// double SIMD), and there is no remainder loop, no runtime size and no test per entry.
// Each entry sums its terms in increasing order of the inner index, starting from C's
// entry or from 0: the roundings of the plain loop (c += A(i, l) B(l, j), l = 0 ..).
//
// Emitted C (rti_ prefix, with_prefix() gives the unit's), for each shape NAME:
//   static void rti_mul_NAME(const rti_real *A, const rti_real *B, rti_int add,
//                            rti_real *C);
#include <string>
#include <vector>

namespace rtigen::emit {

struct ProductShape {
  std::string name;  // the kernel is rti_mul_<name>
  int m = 0, n = 0, k = 0;  // C is m x n, A m x k, B k x n (column-major)
};

// Throws std::invalid_argument for a negative size.
std::string product_kernels(const std::vector<ProductShape>& shapes);

// The condensing's shapes for nx states and nu controls: xux (Gam's columns), xxx
// (the free response, the cost-to-go), uxx (B'P, E_k, G_k), uux (the Hessian blocks);
// for an estimator (mhe) also those of its gain on the nyn last measurements: xyx
// (M_N' T) and uyx (Gam(N, k)' T).
std::vector<ProductShape> condensing_shapes(int nx, int nu, bool mhe, int nyn);

}  // namespace rtigen::emit
