// The QP factorisation shares its Cholesky blocks and the rebuild's unit solves among
// OpenMP threads (settings.threads). This test compiles the kernel with
// OpenMP and checks, on a condensed-MPC-sized QP with many active bounds (so that both
// parallel parts run), that 1 and 2 threads give bitwise the same factor and solution,
// and that the solution satisfies the KKT conditions.
#include <gtest/gtest.h>

#include "condensed_like_qp.hpp"

namespace {

using namespace qptest;

// reduce = 0: the whole H factored, the active bounds rebuilt as a chain (both parallel
// parts); reduce = 1: the kept active bounds fixed, the free block factored in parallel
void check_threads(int reduce) {
  const Problem p = make_problem(11);
  // 64: more threads than processors, which the spinning parts cap at the processors
  Solver s1(p.n, p.m, 1), s2(p.n, p.m, 2), s64(p.n, p.m, 64);
  s1.w.settings.reduce = s2.w.settings.reduce = s64.w.settings.reduce = reduce;
  Vec g2 = p.g;
  for (int j = 0; j < p.n; ++j) g2(j) += 0.3 * std::sin(1.0 + j);
  for (Solver* s : {&s1, &s2, &s64}) {
    ASSERT_EQ(rti_qp_factor(&s->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(solve(*s, p, p.g), RTI_QP_SOLVED);
    // the second factor rebuilds the active set: the chain of active bounds
    ASSERT_EQ(rti_qp_factor(&s->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  }
  int bounds = 0;
  for (int i = 0; i < s1.w.nact; ++i) bounds += s1.w.act[i] < p.n;
  ASSERT_GE(bounds, 32) << "too few active bounds for the parallel rebuild";
  ASSERT_EQ(s1.w.reduced, reduce);
  ASSERT_GE(s1.w.ncpl, 48) << "too small for the parallel Cholesky";
  if (!reduce) ASSERT_GE(s1.w.ncpl - s1.w.nfree, 32) << "too short a chain for the parallel rebuild";
  const int n = p.n;
  EXPECT_TRUE(same_bits(s1.w.L, s2.w.L, n * n));
  EXPECT_TRUE(same_bits(s1.w.L, s64.w.L, n * n));
  EXPECT_TRUE(same_bits(s1.w.Q, s2.w.Q, n * s1.w.nact));
  EXPECT_TRUE(same_bits(s1.w.R, s2.w.R, n * s1.w.nact));
  ASSERT_EQ(solve(s1, p, g2), RTI_QP_SOLVED);
  ASSERT_EQ(solve(s2, p, g2), RTI_QP_SOLVED);
  EXPECT_EQ(s1.w.iter, s2.w.iter);
  EXPECT_TRUE(same_bits(s1.w.z, s2.w.z, n));
  EXPECT_TRUE(same_bits(s1.w.lam, s2.w.lam, n + p.m));
  EXPECT_LE(stationarity(p, g2, s2.w), 1e-8 * (1 + g2.lpNorm<Eigen::Infinity>()));
  Eigen::Map<const Vec> z(s2.w.z, n);
  EXPECT_LE((z - z.cwiseMax(p.lb).cwiseMin(p.ub)).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(QpThreads, OneAndTwoThreadsGiveBitwiseTheSameFactorAndSolution) { check_threads(0); }
TEST(QpThreads, TheSameWithTheReducedFactorisation) { check_threads(1); }

// A pivot that fails in the first, a middle or the last block of the threads' Cholesky:
// the same status at 1 and 2 threads, no thread left waiting for a block (a hang would
// time the test out), and the workspace usable again with a good Hessian.
TEST(QpThreads, AnIndefiniteHessianFailsTheSameWayAtOneAndTwoThreads) {
  const Problem p = make_problem(5);
  for (int pos : {0, 61, p.n - 1}) {
    Mat H = p.H;
    H(pos, pos) = -1.0;
    for (int threads : {1, 2}) {
      Solver s(p.n, p.m, threads);
      s.w.settings.prox = 0;
      EXPECT_EQ(rti_qp_factor(&s.w, H.data(), p.A.data()), RTI_QP_NOT_POSDEF)
          << "pivot " << pos << ", " << threads << " threads";
      ASSERT_EQ(rti_qp_factor(&s.w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
      EXPECT_EQ(solve(s, p, p.g), RTI_QP_SOLVED);
      EXPECT_LE(stationarity(p, p.g, s.w), 1e-8 * (1 + p.g.lpNorm<Eigen::Infinity>()));
    }
  }
}

}  // namespace
