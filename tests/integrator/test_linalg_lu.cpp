// The integrators' small dense LU (generator/kernels/linalg_lu.c, blocked in panels of
// four) against Eigen's partial-pivoting LU: every size from 1 to 33 (full panels,
// partial last panels), solves with one right-hand side and by rows with many,
// sparse matrices (the skipped zero multipliers), and the failure statuses.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

extern "C" {
#include "linalg_lu.h"
}

namespace {
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

Mat random_matrix(int n, std::mt19937& rng, double density) {
  std::uniform_real_distribution<double> v(-1, 1), keep(0, 1);
  Mat a = Mat::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (i == j || keep(rng) < density) a(i, j) = v(rng);
  a.diagonal().array() += 0.1;  // far from singular, but pivoting still swaps rows
  return a;
}

// max |X - Xref| / max(1, max |Xref|)
double rel_error(const Mat& x, const Mat& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / std::max(1.0, ref.cwiseAbs().maxCoeff());
}

TEST(LinalgLu, FactorAndSolvesMatchEigenForEverySize) {
  std::mt19937 rng(7);
  for (double density : {1.0, 0.3}) {
    for (int n = 1; n <= 33; ++n) {
      const Mat a = random_matrix(n, rng, density);
      Mat lu = a;
      std::vector<int> piv(n);
      ASSERT_EQ(rti_lu_factor(n, lu.data(), piv.data()), 0) << n;
      const Eigen::PartialPivLU<Mat> ref(a);
      for (int nrhs : {1, 3, 24, 25}) {
        Mat b = Mat::Random(n, nrhs);
        const Mat x_ref = ref.solve(b);
        Mat x = b;
        rti_lu_solve(n, lu.data(), piv.data(), x.data(), nrhs);
        EXPECT_LT(rel_error(x, x_ref), 1e-11) << "n " << n << " nrhs " << nrhs;
        // by rows: b stored row-major, i.e. the transpose in column-major storage
        Mat bt = b.transpose();
        rti_lu_solve_rows(n, lu.data(), piv.data(), bt.data(), nrhs);
        EXPECT_LT(rel_error(bt.transpose(), x_ref), 1e-11) << "rows, n " << n << " nrhs " << nrhs;
      }
      // The factors themselves: P A = L U with our pivot sequence.
      Mat L = Mat::Identity(n, n), U = Mat::Zero(n, n), pa = a;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) (i > j ? L(i, j) : U(i, j)) = lu(i, j);
      for (int k = 0; k < n; ++k) pa.row(k).swap(pa.row(piv[k]));
      EXPECT_LT(rel_error(L * U, pa), 1e-13) << n;
      // partial pivoting: every multiplier at most 1 in magnitude
      if (n > 1) EXPECT_LE(L.cwiseAbs().maxCoeff(), 1.0) << n;
    }
  }
}

TEST(LinalgLu, SingularAndNonFiniteMatricesGiveTheirStatus) {
  std::mt19937 rng(11);
  for (int n : {1, 4, 5, 9, 30}) {
    Mat a = random_matrix(n, rng, 1.0);
    std::vector<int> piv(n);
    Mat s = a;
    s.col(n - 1) = s.col(0);  // rank deficient: the last step finds no pivot
    if (n > 1) {
      Mat f = s;
      EXPECT_EQ(rti_lu_factor(n, f.data(), piv.data()), n) << n;
    }
    Mat z = Mat::Zero(n, n);
    EXPECT_EQ(rti_lu_factor(n, z.data(), piv.data()), 1) << n;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      Mat b = a;
      b(n / 2, n - 1) = bad;
      const Mat before = b;
      EXPECT_EQ(rti_lu_factor(n, b.data(), piv.data()), -1) << n;
      for (int k = 0; k < n * n; ++k)  // A untouched (the NaN compares unequal to itself)
        EXPECT_TRUE(b.data()[k] == before.data()[k] || (b.data()[k] != b.data()[k] && before.data()[k] != before.data()[k]));
    }
  }
}
}  // namespace
