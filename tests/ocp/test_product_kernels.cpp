// The condensing's register-tiled products (emit/product_kernels), emitted for every
// tile form and compiled as strict C89, against the plain loop
// c = (add ? C(i, j) : 0) + A(i, 0) B(0, j) + A(i, 1) B(1, j) + ... bit for bit, and
// against Eigen to rounding: the same roundings as the loops they replace, and right.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>
#include <vector>

extern "C" {
#include "product_kernels_sizes.h"
}

namespace {
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

TEST(ProductKernels, EveryShapeIsThePlainLoopBitForBit) {
  ASSERT_GE(product_kernel_count, 400);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> v(-1, 1);
  for (int e = 0; e < product_kernel_count; ++e) {
    const product_kernel_entry& f = product_kernel_table[e];
    const int m = f.m, n = f.n, k = f.k;
    Mat A(m, k), B(k, n), C0(m, n);
    for (int i = 0; i < A.size(); ++i) A.data()[i] = v(rng);
    for (int i = 0; i < B.size(); ++i) B.data()[i] = i % 5 == 0 ? 0.0 : v(rng);  // zeros too
    for (int i = 0; i < C0.size(); ++i) C0.data()[i] = v(rng);
    for (int add = 0; add < 2; ++add) {
      // one guard entry past C: a tile must not write outside m x n
      std::vector<double> c(static_cast<size_t>(m) * n + 1, 7.0), ref(c);
      std::memcpy(c.data(), C0.data(), sizeof(double) * m * n);
      std::memcpy(ref.data(), C0.data(), sizeof(double) * m * n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < m; ++i) {
          double s = add ? ref[i + m * j] : 0;
          for (int l = 0; l < k; ++l) s += A(i, l) * B(l, j);
          ref[i + m * j] = s;
        }
      f.mul(A.data(), B.data(), add, c.data());
      ASSERT_EQ(0, std::memcmp(c.data(), ref.data(), sizeof(double) * c.size()))
          << m << " x " << n << " x " << k << ", add " << add;
      const Mat want = (add ? C0 : Mat::Zero(m, n)) + A * B;
      for (int i = 0; i < m * n; ++i) ASSERT_NEAR(c[i], want.data()[i], 1e-13 * (k + 1));
    }
  }
}

}  // namespace
