// The QP factorisation shares its trailing Cholesky columns and the rebuild's unit
// solves among OpenMP threads (settings.threads). This test compiles the kernel with
// OpenMP and checks, on a condensed-MPC-sized QP with many active bounds (so that both
// parallel parts run), that 1 and 2 threads give bitwise the same factor and solution,
// and that the solution satisfies the KKT conditions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

extern "C" {
#include "qp_dense.h"
}

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vec = Eigen::VectorXd;
const double kInf = 1e300 * 1e300;

struct Solver {
  std::vector<rti_real> r;
  std::vector<rti_int> i;
  rti_qp_workspace w{};
  Solver(int n, int m, int threads) : r(RTI_QP_WORKSPACE_REALS(n, m), 0.0), i(RTI_QP_WORKSPACE_INTS(n, m), 0) {
    EXPECT_EQ(rti_qp_init(&w, n, m, r.data(), i.data()), RTI_QP_SOLVED);
    w.settings.threads = threads;
  }
};

struct Problem {
  int n = 160, m = 40;
  Mat H, A;
  Vec g, lb, ub, lbA, ubA;
};

// H = G'G + 0.1 I with G lower triangular (an impulse response, as condensing makes),
// tight bounds so that many of them are active, loose general rows
Problem make_problem(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Problem p;
  const int n = p.n, m = p.m;
  Mat G = Mat::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) G(i, j) = std::pow(0.97, i - j) * (0.5 + 0.5 * U(rng));
  p.H = G.transpose() * G + 0.1 * Mat::Identity(n, n);
  p.A = Mat(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) p.A(i, j) = U(rng);
  p.g = Vec(n);
  for (int j = 0; j < n; ++j) p.g(j) = 2 * U(rng);
  p.lb = Vec::Constant(n, -0.5);
  p.ub = Vec::Constant(n, 0.5);
  p.lbA = Vec::Constant(m, -2);
  p.ubA = Vec::Constant(m, 2);
  return p;
}

int solve(Solver& s, const Problem& p, const Vec& g) {
  return rti_qp_solve(&s.w, g.data(), p.lb.data(), p.ub.data(), p.lbA.data(), p.ubA.data());
}

bool same_bits(const double* a, const double* b, int k) { return std::memcmp(a, b, sizeof(double) * k) == 0; }

// |H z + g - lam| with the multiplier convention of qp_common.h (lam = [bounds; rows],
// H z + g + lam_b + A' lam_r = 0)
double stationarity(const Problem& p, const Vec& g, const rti_qp_workspace& w) {
  Eigen::Map<const Vec> z(w.z, p.n), lam(w.lam, p.n + p.m);
  Vec r = p.H * z + g + lam.head(p.n) + p.A.transpose() * lam.tail(p.m);
  return r.lpNorm<Eigen::Infinity>();
}

TEST(QpThreads, OneAndTwoThreadsGiveBitwiseTheSameFactorAndSolution) {
  const Problem p = make_problem(11);
  Solver s1(p.n, p.m, 1), s2(p.n, p.m, 2);
  Vec g2 = p.g;
  for (int j = 0; j < p.n; ++j) g2(j) += 0.3 * std::sin(1.0 + j);
  for (Solver* s : {&s1, &s2}) {
    ASSERT_EQ(rti_qp_factor(&s->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(solve(*s, p, p.g), RTI_QP_SOLVED);
    // the second factor rebuilds the active set: the chain of active bounds
    ASSERT_EQ(rti_qp_factor(&s->w, p.H.data(), p.A.data()), RTI_QP_SOLVED);
  }
  int bounds = 0;
  for (int i = 0; i < s1.w.nact; ++i) bounds += s1.w.act[i] < p.n;
  ASSERT_GE(bounds, 32) << "too few active bounds for the parallel rebuild";
  ASSERT_GE(s1.w.ncpl, 48) << "too small for the parallel Cholesky";
  const int n = p.n;
  EXPECT_TRUE(same_bits(s1.w.L, s2.w.L, n * n));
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

}  // namespace
