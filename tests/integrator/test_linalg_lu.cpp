// The integrators' small dense LU (generator/kernels/linalg_lu.c, blocked in panels of
// four) against Eigen's partial-pivoting LU: every size from 1 to 33 (full panels,
// partial last panels), solves with one right-hand side and by rows with many,
// sparse matrices (the skipped zero multipliers), and the failure statuses; then the
// straight-line code emitted for fixed sizes (emit/lu_fixed_size) against the loops.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

extern "C" {
#include "linalg_lu.h"
#include "lu_fixed_sizes.h"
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
// Equal entry for entry: the same roundings (== also takes -0 for +0, the one
// difference the straight-line code may make: it subtracts the zero products the loops
// skip).
void expect_same(const double* x, const double* y, int count, const char* what, int n) {
  for (int k = 0; k < count; ++k)
    ASSERT_TRUE(x[k] == y[k]) << what << ", n " << n << ", entry " << k << ": " << x[k] << " vs " << y[k];
}

TEST(LinalgLuFixedSize, SameBitsAsTheLoopsForEverySize) {
  std::mt19937 rng(5);
  ASSERT_GE(lu_fixed_count, 8);
  int sparse_swapped = 0, sparse_unswapped = 0;
  for (int e = 0; e < lu_fixed_count; ++e) {
    const lu_fixed_entry& f = lu_fixed_table[e];
    const int n = f.n, r = f.nrhs;
    // dense (pivoting swaps rows), sparse (zero multipliers), diagonally dominant (none);
    // ten of each, so that a change of rounding anywhere shows
    // (with a pattern: its structural nonzeros only, as a Newton matrix's)
    for (int rep = 0; rep < 30; ++rep) {
      const double density = rep % 3 == 0 ? 1.0 : rep % 3 == 1 ? 0.3 : -1.0;
      Mat a = random_matrix(n, rng, density < 0 ? 0.5 : density);
      if (f.pattern)
        for (int k = 0; k < n * n; ++k)
          if (f.pattern[k] == '0') a.data()[k] = 0;
      if (density < 0) a.diagonal().array() += n;
      Mat lu = a, luf = a;
      std::vector<int> piv(n), pivf(n, -7);
      ASSERT_EQ(rti_lu_factor(n, lu.data(), piv.data()), 0);
      if (f.pattern) {  // both ways through the sparse code: without a swap, and with
        bool swapped = false;
        for (int k = 0; k < n; ++k) swapped = swapped || piv[k] != k;
        ++(swapped ? sparse_swapped : sparse_unswapped);
      }
      if (f.factor) {
        ASSERT_EQ(f.factor(luf.data(), pivf.data()), 0) << n;
        EXPECT_EQ(pivf, piv) << n;
        expect_same(luf.data(), lu.data(), n * n, "factor", n);
      } else {
        luf = lu;
        pivf = piv;
      }
      Mat b = Mat::Random(n, 1), x = b, xf = b;
      rti_lu_solve(n, lu.data(), piv.data(), x.data(), 1);
      f.solve(luf.data(), pivf.data(), xf.data());
      expect_same(xf.data(), x.data(), n, "solve", n);
      // and it solves: a small backward error
      const double scale = a.cwiseAbs().rowwise().sum().maxCoeff() * xf.cwiseAbs().maxCoeff() +
                           b.cwiseAbs().maxCoeff();
      EXPECT_LT((a * xf - b).cwiseAbs().maxCoeff() / scale, n * 1e-15) << n;
      if (f.solve_rows) {
        Mat br = Mat::Random(r, n), xr = br, xrf = br;  // by rows: n rows of r entries
        rti_lu_solve_rows(n, lu.data(), piv.data(), xr.data(), r);
        f.solve_rows(luf.data(), pivf.data(), xrf.data());
        expect_same(xrf.data(), xr.data(), n * r, "solve by rows", n);
      }
    }
    if (!f.factor) continue;
    // the failures: the loops' statuses, and A untouched by a NaN or an Inf
    Mat a = random_matrix(n, rng, 1.0);
    if (f.pattern)
      for (int k = 0; k < n * n; ++k)
        if (f.pattern[k] == '0') a.data()[k] = 0;
    std::vector<int> piv(n), pivf(n);
    if (n > 1) {
      Mat s = a, sf;
      if (f.pattern)
        s.col(n - 1).setZero();  // singular within the pattern
      else
        s.col(n - 1) = s.col(0);
      sf = s;
      EXPECT_EQ(f.factor(sf.data(), pivf.data()), rti_lu_factor(n, s.data(), piv.data())) << n;
    }
    Mat z = Mat::Zero(n, n);
    EXPECT_EQ(f.factor(z.data(), pivf.data()), 1) << n;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      Mat c = a;
      c(n / 2, n - 1) = bad;
      const Mat before = c;
      EXPECT_EQ(f.factor(c.data(), pivf.data()), -1) << n;
      for (int k = 0; k < n * n; ++k)
        EXPECT_TRUE(c.data()[k] == before.data()[k] || (c.data()[k] != c.data()[k] && before.data()[k] != before.data()[k]));
    }
  }
  EXPECT_GT(sparse_swapped, 20);
  EXPECT_GT(sparse_unswapped, 20);
}
}  // namespace
