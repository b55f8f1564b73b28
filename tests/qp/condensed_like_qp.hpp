// A condensed-MPC-sized QP with many active bounds and the solver around the dense QP
// kernel, shared by the tests of the kernel's factorisation (threads, reduced factor).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

extern "C" {
#include "qp_dense.h"
}

namespace qptest {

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
inline Problem make_problem(unsigned seed) {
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

inline int solve(Solver& s, const Problem& p, const Vec& g) {
  return rti_qp_solve(&s.w, g.data(), p.lb.data(), p.ub.data(), p.lbA.data(), p.ubA.data());
}

inline bool same_bits(const double* a, const double* b, int k) { return std::memcmp(a, b, sizeof(double) * k) == 0; }

// |H z + g - lam| with the multiplier convention of qp_common.h (lam = [bounds; rows],
// H z + g + lam_b + A' lam_r = 0)
inline double stationarity(const Problem& p, const Vec& g, const rti_qp_workspace& w) {
  Eigen::Map<const Vec> z(w.z, p.n), lam(w.lam, p.n + p.m);
  Vec r = p.H * z + g + lam.head(p.n) + p.A.transpose() * lam.tail(p.m);
  return r.lpNorm<Eigen::Infinity>();
}

}  // namespace qptest
