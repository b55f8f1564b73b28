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

/* B = A' for column-major A (m x n), so products with A' run as rti_mul_* (the
 * condensing's register-tiled products, emit/product_kernels.cpp). */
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

