// rti_qp_init_in_h: the Cholesky factor L in the free half of the caller's H array (H is
// read in its row-major lower triangle only) and R packed in storage the caller lends,
// which it may use for other things between a solve and the next factorisation (the
// generated solvers keep R in condensing arrays that are dead by then). The answers
// must be those of rti_qp_init bit for bit (the arithmetic is the same), at one and two
// threads, with the reduced factorisation on and off, through warm starts whose solves
// add and drop constraints; H's half that holds the problem must stay as it was.
// rti_qp_init_no_basis: the same layout without the basis Q1, whose products are then
// solves with L and R: the answers must be rti_qp_init's to rounding, on the same active
// sets and iteration counts, and the same bits at one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "condensed_like_qp.hpp"

namespace {

using namespace qptest;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The QP's H (row-major lower triangle) in an array whose other half is NaN: anything
// the solver read there, or left unwritten and then read, would show.
std::vector<double> hessian_with_nan_half(const Problem& p) {
  std::vector<double> h(p.n * p.n);
  for (int i = 0; i < p.n; ++i)
    for (int j = 0; j < p.n; ++j) h[i * p.n + j] = j <= i ? p.H(i, j) : kNaN;
  return h;
}

struct InH {
  std::vector<rti_real> r, rp, h;
  std::vector<rti_int> i;
  rti_qp_workspace w{};
  InH(const Problem& p, int threads, bool basis)
      : r(basis ? RTI_QP_WORKSPACE_REALS_IN_H(p.n, p.m) : RTI_QP_WORKSPACE_REALS_NO_BASIS(p.n, p.m),
          kNaN),
        rp(RTI_QP_R_REALS(p.n), kNaN), h(hessian_with_nan_half(p)), i(RTI_QP_WORKSPACE_INTS(p.n, p.m), 0) {
    EXPECT_EQ((basis ? rti_qp_init_in_h : rti_qp_init_no_basis)(&w, p.n, p.m, r.data(), i.data(),
                                                                h.data(), rp.data()),
              RTI_QP_SOLVED);
    w.settings.threads = threads;
  }
};

int solve(InH& s, const Problem& p, const Vec& g) {
  return rti_qp_solve(&s.w, g.data(), p.lb.data(), p.ub.data(), p.lbA.data(), p.ubA.data());
}

// bit for bit, or (exact false) the same active set and iterations with z and the
// multipliers to rounding (the problem's scale is 1: |z| <= 1, |lam| about 10)
void expect_same_answer(const rti_qp_workspace& a, const rti_qp_workspace& b, int m,
                        const char* what, bool exact = true) {
  EXPECT_EQ(a.iter, b.iter) << what;
  EXPECT_EQ(a.nact, b.nact) << what;
  EXPECT_EQ(a.reduced, b.reduced) << what;
  if (exact) {
    EXPECT_TRUE(same_bits(a.z, b.z, a.n)) << what;
    EXPECT_TRUE(same_bits(a.lam, b.lam, a.n + m)) << what;
    return;
  }
  for (int i = 0; i < a.n + m; ++i) EXPECT_EQ(a.lam[i] != 0, b.lam[i] != 0) << what << ", " << i;
  for (int i = 0; i < a.n; ++i) EXPECT_NEAR(a.z[i], b.z[i], 1e-10) << what << ", z " << i;
  for (int i = 0; i < a.n + m; ++i) EXPECT_NEAR(a.lam[i], b.lam[i], 1e-9) << what << ", lam " << i;
}

// basis false: the answers also at one thread (`one`), bit for bit
void check(int reduce, int threads, bool basis = true) {
  const Problem p = make_problem(11);
  Solver ref(p.n, p.m, threads);
  InH in(p, threads, basis), one(p, 1, basis);
  ref.w.settings.reduce = in.w.settings.reduce = one.w.settings.reduce = reduce;
  const std::vector<double> h0 = in.h;
  int changes = 0;
  auto solve_all = [&](const Vec& g, const char* what) {
    ASSERT_EQ(solve(ref, p, g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(in, p, g), RTI_QP_SOLVED);
    expect_same_answer(ref.w, in.w, p.m, what, basis);
    if (!basis) {
      ASSERT_EQ(solve(one, p, g), RTI_QP_SOLVED);
      expect_same_answer(one.w, in.w, p.m, what);
    }
    changes += ref.w.iter;
  };
  for (int sample = 0; sample < 6; ++sample) {
    Vec g = p.g;
    for (int j = 0; j < p.n; ++j) g(j) += 0.4 * std::sin(1.0 + j + 2.1 * sample);
    ASSERT_EQ(rti_qp_factor(&ref.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor(&in.w, in.h.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor(&one.w, one.h.data(), p.A.data()), RTI_QP_SOLVED);
    solve_all(g, "after a factorisation");
    // a second solve from the same factor, with a turned gradient: drops and adds
    g = -0.5 * g;
    solve_all(g, "the second solve");
    EXPECT_LE(stationarity(p, g, in.w), 1e-8 * (1 + g.lpNorm<Eigen::Infinity>()));
    // the problem's half of H untouched
    for (int i = 0; i < p.n; ++i)
      for (int j = 0; j <= i; ++j)
        ASSERT_TRUE(same_bits(&in.h[i * p.n + j], &h0[i * p.n + j], 1)) << i << ", " << j;
    // R's storage is the caller's again until the next factorisation
    for (double& v : in.rp) v = kNaN;
    for (double& v : one.rp) v = kNaN;
  }
  EXPECT_GE(changes, 20) << "too few active-set changes to exercise adds and drops";
}

TEST(QpInHessian, SameBitsAsTheWorkspaceOfItsOwn) { check(0, 1); }
TEST(QpInHessian, SameBitsWithTheReducedFactorisation) { check(1, 1); }
TEST(QpInHessian, SameBitsAtTwoThreads) {
  check(0, 2);
  check(1, 2);
}
TEST(QpNoBasis, SameAnswersAsTheStoredBasis) { check(0, 1, false); }
TEST(QpNoBasis, SameAnswersWithTheReducedFactorisation) { check(1, 1, false); }
TEST(QpNoBasis, SameBitsAtTwoThreads) {
  check(0, 2, false);
  check(1, 2, false);
}

// A cold start after a reduced factorisation makes the solve factor H in full itself
// (need_full): the rebuild inside the solve writes R, whose storage was scribbled over.
void check_cold_start(bool basis) {
  const Problem p = make_problem(11);
  Solver ref(p.n, p.m, 1);
  InH in(p, 1, basis);
  for (int round = 0; round < 2; ++round) {
    ASSERT_EQ(rti_qp_factor(&ref.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor(&in.w, in.h.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(solve(ref, p, p.g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(in, p, p.g), RTI_QP_SOLVED);
  }
  ASSERT_EQ(ref.w.reduced, 1) << "the kept active set should give a reduced factor";
  rti_qp_cold_start(&ref.w);
  rti_qp_cold_start(&in.w);
  ASSERT_EQ(solve(ref, p, p.g), RTI_QP_SOLVED);
  ASSERT_EQ(solve(in, p, p.g), RTI_QP_SOLVED);
  expect_same_answer(ref.w, in.w, p.m, "after a cold start", basis);
}

TEST(QpInHessian, ColdStartAfterAReducedFactor) { check_cold_start(true); }
TEST(QpNoBasis, ColdStartAfterAReducedFactor) { check_cold_start(false); }

// The workspace without L (and R) is n^2 + O(n + m) reals, R packed n (n - 1) / 2 more,
// against 2 n^2 + O(n + m), and without Q1 too O(n + m); no storage is a bad argument.
TEST(QpInHessian, SizesAndArguments) {
  EXPECT_EQ(RTI_QP_WORKSPACE_REALS(160, 40) - RTI_QP_WORKSPACE_REALS_IN_H(160, 40), 160 * 160);
  EXPECT_EQ(RTI_QP_R_REALS(160), 160 * 159 / 2);
  std::vector<rti_real> r(RTI_QP_WORKSPACE_REALS_IN_H(10, 3)), rp(RTI_QP_R_REALS(10)), h(100);
  std::vector<rti_int> i(RTI_QP_WORKSPACE_INTS(10, 3));
  rti_qp_workspace w{};
  EXPECT_EQ(rti_qp_init_in_h(&w, 10, 3, r.data(), i.data(), nullptr, rp.data()), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_in_h(&w, 10, 3, r.data(), i.data(), h.data(), nullptr), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_in_h(&w, 10, 3, r.data(), i.data(), h.data(), rp.data()), RTI_QP_SOLVED);
  EXPECT_NE(w.Q, nullptr);
  // without Q1: n^2 fewer reals, the same arguments
  EXPECT_EQ(RTI_QP_WORKSPACE_REALS_IN_H(160, 40) - RTI_QP_WORKSPACE_REALS_NO_BASIS(160, 40), 160 * 160);
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), nullptr, rp.data()), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), h.data(), nullptr), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), h.data(), rp.data()), RTI_QP_SOLVED);
  EXPECT_EQ(w.Q, nullptr);
}

}  // namespace
