// The reduced factorisation (qp_dense.h, rti_qp_factor): a factor warm-started with
// many active bounds of coupled variables fixes them and factors only the free block.
// Every solve from it must give the full QP's answer: the same as a cold solve from the
// full factorisation, when nothing changes, when fixed bounds must be released (their
// multipliers turn), when a fixed bound vanishes, and after a cold start.
#include <gtest/gtest.h>

#include "condensed_like_qp.hpp"

namespace {

using namespace qptest;

// the answer of a cold solve (full factorisation, no active set) of p with g
Vec cold_solution(const Problem& p, const Vec& g, const Vec& lb, const Vec& ub) {
  Solver s(p.n, p.m, 1);
  EXPECT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  EXPECT_EQ(rti_qp_solve(&s.w, g.data(), lb.data(), ub.data(), p.lbA.data(), p.ubA.data()), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.reduced, 0);
  return Eigen::Map<const Vec>(s.w.z, p.n);
}

// a solver whose factor is the reduced one (the active set of a solve with p.g kept)
void warm_reduced(Solver& s, const Problem& p) {
  ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(s.w.reduced, 1);
  ASSERT_GE(s.w.nfix, 32);
}

void expect_answer(const Problem& p, const Vec& g, const Vec& lb, const Vec& ub, const Solver& s) {
  const Vec zc = cold_solution(p, g, lb, ub);
  Eigen::Map<const Vec> z(s.w.z, p.n);
  EXPECT_LE((z - zc).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + zc.lpNorm<Eigen::Infinity>()));
  EXPECT_LE(stationarity(p, g, s.w), 1e-8 * (1 + g.lpNorm<Eigen::Infinity>()));
  // multipliers of the bounds have their signs (lam < 0 at a lower bound, > 0 at an upper)
  for (int i = 0; i < s.w.nact; ++i) {
    const int c = s.w.act[i];
    if (c < p.n) EXPECT_LE(s.w.side[i] * s.w.lam[c], 1e-9 * (1 + g.lpNorm<Eigen::Infinity>())) << c;
  }
}

TEST(QpReduced, SameProblemNeedsNoIterations) {
  const Problem p = make_problem(11);
  Solver s(p.n, p.m, 1);
  warm_reduced(s, p);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.iter, 0);
  EXPECT_EQ(s.w.reduced, 1);
  expect_answer(p, p.g, p.lb, p.ub, s);
}

TEST(QpReduced, NearbyGradientKeepsTheReducedFactor) {
  const Problem p = make_problem(12);
  Solver s(p.n, p.m, 1);
  warm_reduced(s, p);
  Vec g = p.g;
  for (int j = 0; j < p.n; ++j) g(j) += 0.01 * std::cos(2.0 * j);
  ASSERT_EQ(solve(s, p, g), RTI_QP_SOLVED);
  expect_answer(p, g, p.lb, p.ub, s);
}

TEST(QpReduced, TurnedMultipliersReleaseTheirBounds) {
  const Problem p = make_problem(13);
  Solver s(p.n, p.m, 1);
  warm_reduced(s, p);
  const Vec g = -p.g;  // most fixed bounds are now on the wrong side
  ASSERT_EQ(solve(s, p, g), RTI_QP_SOLVED);
  expect_answer(p, g, p.lb, p.ub, s);
  // and the next factor starts from the new active set
  ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(solve(s, p, g), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.iter, 0);
  expect_answer(p, g, p.lb, p.ub, s);
}

TEST(QpReduced, VanishedFixedBoundFreesItsVariable) {
  const Problem p = make_problem(14);
  Solver s(p.n, p.m, 1);
  warm_reduced(s, p);
  Vec lb = p.lb, ub = p.ub;
  int freed = 0;
  for (int j = 0; j < p.n && freed < 5; ++j)
    if (s.w.fix[j]) {
      lb(j) = -kInf;
      ub(j) = kInf;
      ++freed;
    }
  ASSERT_EQ(freed, 5);
  ASSERT_EQ(rti_qp_solve(&s.w, p.g.data(), lb.data(), ub.data(), p.lbA.data(), p.ubA.data()), RTI_QP_SOLVED);
  expect_answer(p, p.g, lb, ub, s);
}

TEST(QpReduced, ColdStartAfterAReducedFactor) {
  const Problem p = make_problem(15);
  Solver s(p.n, p.m, 1);
  warm_reduced(s, p);
  rti_qp_cold_start(&s.w);
  EXPECT_EQ(s.w.nact, 0);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.reduced, 0);  // the cold start's full factorisation
  expect_answer(p, p.g, p.lb, p.ub, s);
}

TEST(QpReduced, SettingOffFactorsTheWholeMatrix) {
  const Problem p = make_problem(16);
  Solver s(p.n, p.m, 1);
  s.w.settings.reduce = 0;
  ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.reduced, 0);
  ASSERT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.iter, 0);
  expect_answer(p, p.g, p.lb, p.ub, s);
}

}  // namespace
