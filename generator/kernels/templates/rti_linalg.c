/* Small dense linear algebra of the RTI solvers (NMPC and MHE templates): column-major
 * matrices, sizes as arguments (constants at the call sites, so the compiler unrolls).
 * Template: pasted into a generated unit before ocp_rti.c / mhe_rti.c. */

/* y += alpha * A x for column-major A (m x n). */
static void rti_gemv(rti_int m, rti_int n, rti_real alpha, const rti_real *A,
                     const rti_real *x, rti_real *y)
{
  rti_int i, j;
  for (j = 0; j < n; ++j) {
    rti_real xj = alpha * x[j];
    if (xj == 0) continue;
    for (i = 0; i < m; ++i) y[i] += A[i + m * j] * xj;
  }
}

/* y += alpha * A' x for column-major A (m x n). */
static void rti_gemv_t(rti_int m, rti_int n, rti_real alpha, const rti_real *A,
                       const rti_real *x, rti_real *y)
{
  rti_int i, j;
  for (j = 0; j < n; ++j) {
    rti_real acc = 0;
    for (i = 0; i < m; ++i) acc += A[i + m * j] * x[i];
    y[j] += alpha * acc;
  }
}

/* C = beta C + A B, column-major, A m x k, B k x n; C is not read when beta == 0.
 * Zero entries of B skip their column of A (sparse Jacobians such as the residuals'). */
static void rti_gemm_nn(rti_int m, rti_int n, rti_int k, const rti_real *A, const rti_real *B,
                        rti_real beta, rti_real *C)
{
  rti_int i, j, l;
  for (j = 0; j < n; ++j) {
    for (i = 0; i < m; ++i) C[i + m * j] = beta == 0 ? 0 : beta * C[i + m * j];
    for (l = 0; l < k; ++l) {
      rti_real b = B[l + k * j];
      if (b == 0) continue;
      for (i = 0; i < m; ++i) C[i + m * j] += A[i + m * l] * b;
    }
  }
}

/* The same for dense B (the condensing's sensitivity blocks): no test per entry; each
 * column of C is summed over k in blocks of 8 rows (then 4) held in scalar locals
 * (they cannot alias A or B, so any compiler keeps them in registers, vectorising or
 * not: -O2 and a Cortex-M as well as -O3; the sizes are constants at every call
 * site). The roundings are those of the plain loops. k >= 1. */
static void rti_gemm_nn_dense(rti_int m, rti_int n, rti_int k, const rti_real *A,
                              const rti_real *B, rti_real beta, rti_real *C)
{
  rti_int i, j, l, ii;
  for (j = 0; j < n; ++j) {
    rti_real *c = C + m * j, acc[8];
    const rti_real *b = B + k * j, *a;
    for (i = 0; i + 8 <= m; i += 8) {
      rti_real c0, c1, c2, c3, c4, c5, c6, c7, bl = b[0];
      a = A + i;
      c0 = (beta == 0 ? 0 : beta * c[i]) + a[0] * bl;
      c1 = (beta == 0 ? 0 : beta * c[i + 1]) + a[1] * bl;
      c2 = (beta == 0 ? 0 : beta * c[i + 2]) + a[2] * bl;
      c3 = (beta == 0 ? 0 : beta * c[i + 3]) + a[3] * bl;
      c4 = (beta == 0 ? 0 : beta * c[i + 4]) + a[4] * bl;
      c5 = (beta == 0 ? 0 : beta * c[i + 5]) + a[5] * bl;
      c6 = (beta == 0 ? 0 : beta * c[i + 6]) + a[6] * bl;
      c7 = (beta == 0 ? 0 : beta * c[i + 7]) + a[7] * bl;
      for (l = 1; l < k; ++l) {
        bl = b[l];
        a += m;
        c0 += a[0] * bl;
        c1 += a[1] * bl;
        c2 += a[2] * bl;
        c3 += a[3] * bl;
        c4 += a[4] * bl;
        c5 += a[5] * bl;
        c6 += a[6] * bl;
        c7 += a[7] * bl;
      }
      c[i] = c0;
      c[i + 1] = c1;
      c[i + 2] = c2;
      c[i + 3] = c3;
      c[i + 4] = c4;
      c[i + 5] = c5;
      c[i + 6] = c6;
      c[i + 7] = c7;
    }
    /* after full blocks, a block of 4 rows before the last 1 to 7 (a remainder loop of
       4 or more rows vectorised badly there; alone, for m < 8, it does well) */
    if (i > 0 && i + 4 <= m) {
      rti_real c0, c1, c2, c3, bl = b[0];
      a = A + i;
      c0 = (beta == 0 ? 0 : beta * c[i]) + a[0] * bl;
      c1 = (beta == 0 ? 0 : beta * c[i + 1]) + a[1] * bl;
      c2 = (beta == 0 ? 0 : beta * c[i + 2]) + a[2] * bl;
      c3 = (beta == 0 ? 0 : beta * c[i + 3]) + a[3] * bl;
      for (l = 1; l < k; ++l) {
        bl = b[l];
        a += m;
        c0 += a[0] * bl;
        c1 += a[1] * bl;
        c2 += a[2] * bl;
        c3 += a[3] * bl;
      }
      c[i] = c0;
      c[i + 1] = c1;
      c[i + 2] = c2;
      c[i + 3] = c3;
      i += 4;
    }
    if (i < m) {
      rti_int mb = m - i;
      a = A + i;
      for (ii = 0; ii < mb; ++ii) acc[ii] = (beta == 0 ? 0 : beta * c[i + ii]) + a[ii] * b[0];
      for (l = 1; l < k; ++l) {
        rti_real bl = b[l];
        a += m;
        for (ii = 0; ii < mb; ++ii) acc[ii] += a[ii] * bl;
      }
      for (ii = 0; ii < mb; ++ii) c[i + ii] = acc[ii];
    }
  }
}

#if RTI_NYN > 0 /* its one use: the terminal cost's Gauss-Newton block */
/* C = beta C + A' B, column-major, A k x m, B k x n; C is not read when beta == 0. */
static void rti_gemm_tn(rti_int m, rti_int n, rti_int k, const rti_real *A, const rti_real *B,
                        rti_real beta, rti_real *C)
{
  rti_int i, j, l;
  for (j = 0; j < n; ++j)
    for (i = 0; i < m; ++i) {
      rti_real acc = 0;
      for (l = 0; l < k; ++l) acc += A[l + k * i] * B[l + k * j];
      C[i + m * j] = beta == 0 ? acc : beta * C[i + m * j] + acc;
    }
}
#endif

/* 1 if the n x n column-major W has no nonzero off its diagonal. */
static rti_int rti_is_diagonal(rti_int n, const rti_real *W)
{
  rti_int i, j;
  for (j = 0; j < n; ++j)
    for (i = 0; i < n; ++i)
      if (i != j && W[i + n * j] != 0) return 0;
  return 1;
}

/* C = D B for the diagonal of the m x m column-major D and B m x n: the value of
 * rti_gemm_nn(m, n, m, D, B, 0, C) for a diagonal D (its other terms are zeros). */
static void rti_scale_rows(rti_int m, rti_int n, const rti_real *D, const rti_real *B, rti_real *C)
{
  rti_int i, j;
  for (j = 0; j < n; ++j)
    for (i = 0; i < m; ++i) C[i + m * j] = D[i + m * i] * B[i + m * j];
}

/* B = A' for column-major A (m x n), so products with A' run as rti_gemm_nn_dense. */
static void rti_transpose(rti_int m, rti_int n, const rti_real *A, rti_real *B)
{
  rti_int i, j;
  for (j = 0; j < n; ++j)
    for (i = 0; i < m; ++i) B[j + n * i] = A[i + m * j];
}

static void rti_copy(rti_int n, const rti_real *a, rti_real *b)
{
  rti_int i;
  for (i = 0; i < n; ++i) b[i] = a[i];
}

static void rti_zero(rti_int n, rti_real *a)
{
  rti_int i;
  for (i = 0; i < n; ++i) a[i] = 0;
}

static rti_int rti_all_finite(rti_int n, const rti_real *v)
{
  rti_int i;
  for (i = 0; i < n; ++i)
    if (!rti_is_finite(v[i])) return 0;
  return 1;
}

