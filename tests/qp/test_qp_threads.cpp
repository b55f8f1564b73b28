// The QP factorisation shares its Cholesky blocks and the rebuild's unit solves among
// OpenMP threads (settings.threads), or the Cholesky blocks among the threads of the
// caller's own parallel region (rti_qp_factor_hessian_begin / _share / _end, as the
// condensing does). This test compiles the kernel with OpenMP and checks, on a
// condensed-MPC-sized QP with many active bounds (so that both parallel parts run),
// that 1 and 2 threads give bitwise the same factor and solution, and that the
// solution satisfies the KKT conditions.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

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

// The Hessian part factored by the threads of the caller's region: one begins, all
// share (the late ones find nothing left), one ends; with 1 to 4 threads sharing, the
// same status and bits as rti_qp_factor_hessian_prechecked, for a good Hessian (full
// and reduced factorisation) and for one whose pivot fails in a middle block (no
// thread left waiting: a hang would time the test out).
int factor_hessian_shared(Solver& s, const double* H, int threads) {
  int status = -1;
#pragma omp parallel num_threads(threads)
  {
#pragma omp single
    rti_qp_factor_hessian_begin(&s.w, H);
    rti_qp_factor_hessian_share(&s.w);
#pragma omp single
    status = rti_qp_factor_hessian_end(&s.w);
    rti_qp_factor_hessian_share(&s.w);  // too late: nothing left to take
  }
  return status;
}

TEST(QpThreads, TheHessianPartSharedInTheCallersRegionGivesTheSameBits) {
  const Problem p = make_problem(11);
  for (int reduce : {0, 1})
    for (int threads = 1; threads <= 4; ++threads) {
      // the same history for both: a first factor and solve, so that the later ones
      // are warm (reduced when allowed), a failing Hessian, a good one again
      Solver s(p.n, p.m, 1), ref(p.n, p.m, 1);
      for (Solver* o : {&s, &ref}) {
        o->w.settings.reduce = reduce;
        o->w.settings.prox = 0;
        ASSERT_EQ(rti_qp_factor(&o->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
        ASSERT_EQ(solve(*o, p, p.g), RTI_QP_SOLVED);
      }
      // the failing pivot at a variable off its bounds (a fixed one is not factored)
      int free_var = 61;
      while (std::abs(s.w.z[free_var]) > 0.49) ++free_var;
      Mat bad = p.H;
      bad(free_var, free_var) = -1.0;
      EXPECT_EQ(factor_hessian_shared(s, bad.data(), threads), RTI_QP_NOT_POSDEF) << threads;
      EXPECT_EQ(rti_qp_factor_hessian_prechecked(&ref.w, bad.data()), RTI_QP_NOT_POSDEF);
      for (Solver* o : {&s, &ref}) {
        ASSERT_EQ(rti_qp_factor(&o->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
        ASSERT_EQ(solve(*o, p, p.g), RTI_QP_SOLVED);
      }
      ASSERT_EQ(factor_hessian_shared(s, p.H.data(), threads), RTI_QP_SOLVED) << threads;
      ASSERT_EQ(rti_qp_factor_hessian_prechecked(&ref.w, p.H.data()), RTI_QP_SOLVED);
      EXPECT_EQ(s.w.reduced, reduce);
      EXPECT_EQ(s.w.ncpl, ref.w.ncpl);
      ASSERT_GE(s.w.ncpl, 48) << "too small to share";
      EXPECT_TRUE(same_bits(s.w.L, ref.w.L, p.n * p.n)) << threads << " threads";
      for (Solver* o : {&s, &ref}) {
        ASSERT_EQ(rti_qp_factor_rows(&o->w, p.A.data()), RTI_QP_SOLVED);
        ASSERT_EQ(solve(*o, p, p.g), RTI_QP_SOLVED);
      }
      EXPECT_EQ(s.w.iter, ref.w.iter);
      EXPECT_TRUE(same_bits(s.w.z, ref.w.z, p.n)) << threads << " threads";
      EXPECT_TRUE(same_bits(s.w.lam, ref.w.lam, p.n + p.m)) << threads << " threads";
      EXPECT_LE(stationarity(p, p.g, s.w), 1e-8 * (1 + p.g.lpNorm<Eigen::Infinity>()));
    }
}

// The end of a shared factor takes the blocks nobody took: a caller that never shares
// (one thread, or the ending thread of two while only the other shares) gets the
// factor and status of rti_qp_factor_hessian_prechecked, not a wait for ever (which
// would time the test out).
TEST(QpThreads, TheEndOfASharedFactorFactorsWhatNobodyShared) {
  const Problem p = make_problem(11);
  Mat bad = p.H;
  bad(70, 70) = -1.0;
  for (const Mat* H : {&p.H, static_cast<const Mat*>(&bad)}) {
    Solver ref(p.n, p.m, 1), alone(p.n, p.m, 1), pair(p.n, p.m, 2);
    for (Solver* o : {&ref, &alone, &pair}) o->w.settings.prox = 0;  // no proximal retry
    const int want = rti_qp_factor_hessian_prechecked(&ref.w, H->data());
    ASSERT_EQ(want, H == &p.H ? RTI_QP_SOLVED : RTI_QP_NOT_POSDEF);
    rti_qp_factor_hessian_begin(&alone.w, H->data());
    EXPECT_EQ(rti_qp_factor_hessian_end(&alone.w), want);
    EXPECT_TRUE(same_bits(alone.w.L, ref.w.L, p.n * p.n));
    rti_qp_factor_hessian_begin(&pair.w, H->data());
    int status = -1;
#pragma omp parallel num_threads(2)
    {
      if (omp_get_thread_num() == 0)
        status = rti_qp_factor_hessian_end(&pair.w);
      else
        rti_qp_factor_hessian_share(&pair.w);
    }
    EXPECT_EQ(status, want);
    EXPECT_TRUE(same_bits(pair.w.L, ref.w.L, p.n * p.n));
  }
}

// rti_qp_factor_hessian_begin_known: a caller that found the coupling and the largest
// diagonal entry as it wrote H (the MHE's parts) gets the factor its scan would give:
// the same order, decoupled block and bits, with variables whose row and column hold
// only their diagonal among coupled ones; a coupling that is wrong shows in the order.
TEST(QpThreads, TheCouplingTheCallerFoundGivesTheFactorTheScanGives) {
  const Problem p = make_problem(7);
  Mat H = p.H;
  for (int v : {3, 40, 41, p.n - 1}) {  // decoupled: only the diagonal in row and column
    const double d = H(v, v);
    H.row(v).setZero();
    H.col(v).setZero();
    H(v, v) = d;
  }
  std::vector<rti_int> coupled(p.n, 0);
  double hmax = 0;
  for (int i = 0; i < p.n; ++i) {
    hmax = std::max(hmax, std::abs(H(i, i)));
    for (int j = 0; j < p.n; ++j) coupled[i] |= j != i && H(i, j) != 0;
  }
  for (int threads : {1, 2}) {
    Solver s(p.n, p.m, threads), ref(p.n, p.m, 1);
    int status = -1;
#pragma omp parallel num_threads(threads)
    {
#pragma omp single
      rti_qp_factor_hessian_begin_known(&s.w, H.data(), coupled.data(), hmax);
      rti_qp_factor_hessian_share(&s.w);
#pragma omp single
      status = rti_qp_factor_hessian_end(&s.w);
    }
    ASSERT_EQ(status, RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_factor_hessian_prechecked(&ref.w, H.data()), RTI_QP_SOLVED);
    EXPECT_EQ(s.w.ncpl, p.n - 4);
    EXPECT_EQ(s.w.ncpl, ref.w.ncpl);
    EXPECT_EQ(s.w.hmax, ref.w.hmax);
    for (int i = 0; i < p.n; ++i) EXPECT_EQ(s.w.perm[i], ref.w.perm[i]) << i;
    EXPECT_TRUE(same_bits(s.w.L, ref.w.L, p.n * p.n)) << threads << " threads";
  }
  // told that a decoupled variable is coupled, the QP factors it among the coupled ones
  coupled[40] = 1;
  Solver s(p.n, p.m, 1);
  rti_qp_factor_hessian_begin_known(&s.w, H.data(), coupled.data(), hmax);
  rti_qp_factor_hessian_share(&s.w);
  ASSERT_EQ(rti_qp_factor_hessian_end(&s.w), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.ncpl, p.n - 3);
}

}  // namespace
