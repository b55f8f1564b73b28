// rti_qp_init_no_basis: rti_qp_init_in_h's layout (L in the free half of the caller's H
// array, R packed in storage the caller lends) without the basis Q1, whose products are
// then solves with L and R. The answers must be those of rti_qp_init (its stored Q1) to
// rounding, on the same active sets and iteration counts, and the same bits at one and
// two threads, with the reduced factorisation on and off, through warm starts whose
// solves add and drop constraints; H's half that holds the problem must stay as it was.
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

struct NoBasis {
  std::vector<rti_real> r, rp, h;
  std::vector<rti_int> i;
  rti_qp_workspace w{};
  NoBasis(const Problem& p, int threads)
      : r(RTI_QP_WORKSPACE_REALS_NO_BASIS(p.n, p.m), kNaN), rp(RTI_QP_R_REALS(p.n), kNaN),
        h(hessian_with_nan_half(p)), i(RTI_QP_WORKSPACE_INTS(p.n, p.m), 0) {
    EXPECT_EQ(rti_qp_init_no_basis(&w, p.n, p.m, r.data(), i.data(), h.data(), rp.data()),
              RTI_QP_SOLVED);
    w.settings.threads = threads;
  }
};

int solve(NoBasis& s, const Problem& p, const Vec& g) {
  return rti_qp_solve(&s.w, g.data(), p.lb.data(), p.ub.data(), p.lbA.data(), p.ubA.data());
}

// the same active set and iterations, z and the multipliers to rounding (the
// problem's scale is 1: |z| <= 1, |lam| about 10)
void expect_same_answer(const rti_qp_workspace& a, const rti_qp_workspace& b, int m,
                        const char* what) {
  EXPECT_EQ(a.iter, b.iter) << what;
  EXPECT_EQ(a.nact, b.nact) << what;
  EXPECT_EQ(a.reduced, b.reduced) << what;
  for (int i = 0; i < a.n + m; ++i) EXPECT_EQ(a.lam[i] != 0, b.lam[i] != 0) << what << ", " << i;
  for (int i = 0; i < a.n; ++i) EXPECT_NEAR(a.z[i], b.z[i], 1e-10) << what << ", z " << i;
  for (int i = 0; i < a.n + m; ++i) EXPECT_NEAR(a.lam[i], b.lam[i], 1e-9) << what << ", lam " << i;
}

void expect_same_bits(const rti_qp_workspace& a, const rti_qp_workspace& b, int m,
                      const char* what) {
  EXPECT_EQ(a.iter, b.iter) << what;
  EXPECT_TRUE(same_bits(a.z, b.z, a.n)) << what;
  EXPECT_TRUE(same_bits(a.lam, b.lam, a.n + m)) << what;
}

void check(int reduce, int threads) {
  const Problem p = make_problem(11);
  Solver ref(p.n, p.m, threads);
  NoBasis in(p, threads), one(p, 1);
  ref.w.settings.reduce = in.w.settings.reduce = one.w.settings.reduce = reduce;
  const std::vector<double> h0 = in.h;
  int changes = 0;
  for (int sample = 0; sample < 6; ++sample) {
    Vec g = p.g;
    for (int j = 0; j < p.n; ++j) g(j) += 0.4 * std::sin(1.0 + j + 2.1 * sample);
    ASSERT_EQ(rti_qp_factor(&ref.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor(&in.w, in.h.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor(&one.w, one.h.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(solve(ref, p, g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(in, p, g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(one, p, g), RTI_QP_SOLVED);
    expect_same_answer(ref.w, in.w, p.m, "after a factorisation");
    expect_same_bits(one.w, in.w, p.m, "after a factorisation, 1 and n threads");
    changes += ref.w.iter;
    // a second solve from the same factor, with a turned gradient: drops and adds
    g = -0.5 * g;
    ASSERT_EQ(solve(ref, p, g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(in, p, g), RTI_QP_SOLVED);
    ASSERT_EQ(solve(one, p, g), RTI_QP_SOLVED);
    expect_same_answer(ref.w, in.w, p.m, "the second solve");
    expect_same_bits(one.w, in.w, p.m, "the second solve, 1 and n threads");
    changes += ref.w.iter;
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

TEST(QpNoBasis, SameAnswersAsTheWorkspaceOfItsOwn) { check(0, 1); }
TEST(QpNoBasis, SameAnswersWithTheReducedFactorisation) { check(1, 1); }
TEST(QpNoBasis, SameBitsAtTwoThreads) {
  check(0, 2);
  check(1, 2);
}

// A cold start after a reduced factorisation makes the solve factor H in full itself
// (need_full): the rebuild inside the solve writes R, whose storage was scribbled over.
TEST(QpNoBasis, ColdStartAfterAReducedFactor) {
  const Problem p = make_problem(11);
  Solver ref(p.n, p.m, 1);
  NoBasis in(p, 1);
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
  expect_same_answer(ref.w, in.w, p.m, "after a cold start");
}

// The workspace without L, R and Q1 is O(n + m) reals, n^2 fewer than rti_qp_init_in_h's;
// no storage is a bad argument.
TEST(QpNoBasis, SizesAndArguments) {
  EXPECT_EQ(RTI_QP_WORKSPACE_REALS_IN_H(160, 40) - RTI_QP_WORKSPACE_REALS_NO_BASIS(160, 40), 160 * 160);
  std::vector<rti_real> r(RTI_QP_WORKSPACE_REALS_NO_BASIS(10, 3)), rp(RTI_QP_R_REALS(10)), h(100);
  std::vector<rti_int> i(RTI_QP_WORKSPACE_INTS(10, 3));
  rti_qp_workspace w{};
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), nullptr, rp.data()), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), h.data(), nullptr), RTI_QP_BAD_INPUT);
  EXPECT_EQ(rti_qp_init_no_basis(&w, 10, 3, r.data(), i.data(), h.data(), rp.data()), RTI_QP_SOLVED);
  EXPECT_EQ(w.Q, nullptr);
}

}  // namespace
