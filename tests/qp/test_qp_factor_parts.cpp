// The factorisation in two parts (qp_dense.h: rti_qp_factor_hessian, then
// rti_qp_factor_rows, or that by row ranges and rti_qp_factor_rows_finish; the Hessian
// part also without its check, rti_qp_factor_hessian_prechecked), as the NMPC's
// condensing calls it: H is factored while the rows are still being built. The two parts must do what rti_qp_factor does, bit for bit,
// for the full and for the reduced factorisation, and refuse to be used out of order
// or with a non-finite A without leaving a half-built factor that a solve would use.
#include <gtest/gtest.h>

#include <cmath>

#include "condensed_like_qp.hpp"

namespace {

using namespace qptest;

enum class Parts { kWhole, kTwo, kRowRanges, kPrechecked };

// factor (whole, in two parts, or with the rows' part by row ranges, the later rows
// first as another thread might) and solve with g, warm from the solver's active set
int factor_and_solve(Solver& s, const Problem& p, const Vec& g, Parts parts) {
  int st;
  if (parts == Parts::kWhole) {
    st = rti_qp_factor(&s.w, p.H.data(), p.A.data());
  } else {
    st = parts == Parts::kPrechecked ? rti_qp_factor_hessian_prechecked(&s.w, p.H.data())
                                     : rti_qp_factor_hessian(&s.w, p.H.data());
    if (parts == Parts::kTwo || parts == Parts::kPrechecked) {
      if (st == RTI_QP_SOLVED) st = rti_qp_factor_rows(&s.w, p.A.data());
    } else {
      const int cut[] = {p.m, 2 * p.m / 3, p.m / 4, 0};
      for (int k = 0; k < 3 && st == RTI_QP_SOLVED; ++k)
        st = rti_qp_factor_rows_range(&s.w, p.A.data(), cut[k + 1], cut[k]);
      if (st == RTI_QP_SOLVED) st = rti_qp_factor_rows_finish(&s.w, p.A.data());
    }
  }
  return st == RTI_QP_SOLVED ? solve(s, p, g) : st;
}

TEST(QpFactorParts, SameBitsAsTheWholeFactorisation) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Problem p = make_problem(20 + seed);
    Solver whole(p.n, p.m, 1), parts(p.n, p.m, 1), ranges(p.n, p.m, 1), pre(p.n, p.m, 1);
    Vec g = p.g;
    bool saw_reduced = false, saw_full = false;
    // a sequence of nearby problems, each factored warm from the last solve's active
    // set: the first factor is the full one, the later ones mostly reduced
    for (int k = 0; k < 6; ++k) {
      for (int j = 0; j < p.n; ++j) g(j) = p.g(j) + 0.05 * k * std::sin(1.0 + j + seed);
      ASSERT_EQ(factor_and_solve(whole, p, g, Parts::kWhole), RTI_QP_SOLVED);
      ASSERT_EQ(factor_and_solve(parts, p, g, Parts::kTwo), RTI_QP_SOLVED);
      ASSERT_EQ(factor_and_solve(ranges, p, g, Parts::kRowRanges), RTI_QP_SOLVED);
      ASSERT_EQ(factor_and_solve(pre, p, g, Parts::kPrechecked), RTI_QP_SOLVED);
      (whole.w.reduced ? saw_reduced : saw_full) = true;
      for (const Solver* o : {&parts, &ranges, &pre}) {
        EXPECT_EQ(o->w.reduced, whole.w.reduced);
        EXPECT_EQ(o->w.iter, whole.w.iter);
        EXPECT_EQ(o->w.nact, whole.w.nact);
        EXPECT_TRUE(same_bits(o->w.z, whole.w.z, p.n)) << "seed " << seed << " k " << k;
        EXPECT_TRUE(same_bits(o->w.lam, whole.w.lam, p.n + p.m)) << "seed " << seed << " k " << k;
      }
      EXPECT_LE(stationarity(p, g, parts.w), 1e-8 * (1 + g.lpNorm<Eigen::Infinity>()));
    }
    EXPECT_TRUE(saw_reduced) << seed;
    EXPECT_TRUE(saw_full) << seed;
  }
}

TEST(QpFactorParts, RowsPartOnlyRightAfterTheHessianPart) {
  const Problem p = make_problem(31);
  Solver s(p.n, p.m, 1);
  EXPECT_EQ(rti_qp_factor_rows(&s.w, p.A.data()), RTI_QP_NOT_FACTORED);
  ASSERT_EQ(rti_qp_factor_hessian(&s.w, p.H.data()), RTI_QP_SOLVED);
  EXPECT_EQ(solve(s, p, p.g), RTI_QP_NOT_FACTORED);  // half factored: no solve yet
  ASSERT_EQ(rti_qp_factor_rows(&s.w, p.A.data()), RTI_QP_SOLVED);
  EXPECT_EQ(rti_qp_factor_rows(&s.w, p.A.data()), RTI_QP_NOT_FACTORED);  // once per H
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  EXPECT_LE(stationarity(p, p.g, s.w), 1e-8 * (1 + p.g.lpNorm<Eigen::Infinity>()));
}

TEST(QpFactorParts, NonFiniteInputIsRefused) {
  const Problem p = make_problem(32);
  Solver s(p.n, p.m, 1), ref(p.n, p.m, 1);
  ASSERT_EQ(factor_and_solve(s, p, p.g, Parts::kTwo), RTI_QP_SOLVED);
  // NaN in H: refused before anything is touched, the factor in place stays usable
  Problem bad = p;
  bad.H(3, 2) = std::nan("");
  EXPECT_EQ(rti_qp_factor_hessian(&s.w, bad.H.data()), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_factor_rows(&s.w, p.A.data()), RTI_QP_NOT_FACTORED);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  // Inf in A after a good H: refused, and no solve until both parts are done again
  bad = p;
  bad.A(5, 7) = kInf;
  ASSERT_EQ(rti_qp_factor_hessian(&s.w, p.H.data()), RTI_QP_SOLVED);
  EXPECT_EQ(rti_qp_factor_rows(&s.w, bad.A.data()), RTI_QP_BAD_INPUT);
  EXPECT_EQ(solve(s, p, p.g), RTI_QP_NOT_FACTORED);
  // the same by row ranges: the range with the Inf refuses it, the others are fine,
  // and without the finish there is no solve; a range outside A is refused
  ASSERT_EQ(rti_qp_factor_hessian(&s.w, p.H.data()), RTI_QP_SOLVED);
  EXPECT_EQ(rti_qp_factor_rows_range(&s.w, bad.A.data(), 6, p.m), RTI_QP_SOLVED);
  EXPECT_EQ(rti_qp_factor_rows_range(&s.w, bad.A.data(), 0, 6), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_factor_rows_range(&s.w, p.A.data(), 0, p.m + 1), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_factor_rows_range(&s.w, p.A.data(), 3, 2), RTI_QP_BAD_INPUT);
  EXPECT_EQ(solve(s, p, p.g), RTI_QP_NOT_FACTORED);
  // and the workspace then solves as a fresh one does
  ASSERT_EQ(factor_and_solve(s, p, p.g, Parts::kRowRanges), RTI_QP_SOLVED);
  ASSERT_EQ(factor_and_solve(ref, p, p.g, Parts::kWhole), RTI_QP_SOLVED);
  Eigen::Map<const Vec> z(s.w.z, p.n), zr(ref.w.z, p.n);
  EXPECT_LE((z - zr).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + zr.lpNorm<Eigen::Infinity>()));
}

}  // namespace
