// Generated QPs with a known solution (DAQP's generate_test_QP idea): choose z*, an active
// set and multipliers, build g and the bounds so that KKT holds, and check the kernel
// finds z*. Condensed-MPC-like data (H = G'G + R with G lower triangular, rows of G as
// state constraints), degenerate cases, infeasible ones, warm start and bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

extern "C" {
#include "qp_dense.h"
#include "qp_ipm.h"
}

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vec = Eigen::VectorXd;
const double kInf = std::numeric_limits<double>::infinity();

struct Qp {
  int n = 0, m = 0;
  Mat H, A;
  Vec g, lb, ub, lbA, ubA, zstar;
};

struct Solver {
  std::vector<rti_real> r;
  std::vector<rti_int> i;
  rti_qp_workspace w{};
  Solver(int n, int m) : r(RTI_QP_WORKSPACE_REALS(n, m)), i(RTI_QP_WORKSPACE_INTS(n, m)) {
    EXPECT_EQ(rti_qp_init(&w, n, m, r.data(), i.data()), RTI_QP_SOLVED);
  }
  int solve(const Qp& q) {
    return rti_qp_solve(&w, q.g.data(), q.lb.data(), q.ub.data(), q.lbA.data(), q.ubA.data());
  }
  Vec z() const { return Eigen::Map<const Vec>(w.z, w.n); }
};

struct Options {
  int n = 40, m = 20;
  int active_bounds = 8, active_rows = 6;
  int weak = 0;        // active constraints with zero multiplier
  int dependent = 0;   // extra active rows that are sums of two active rows
  int equalities = 0;  // active rows turned into equalities
};

// condensed-MPC-like: G lower triangular (a stable impulse response), H = G'G + r I
Qp make_qp(std::mt19937& rng, const Options& o) {
  std::uniform_real_distribution<double> U(-1, 1), P(0.2, 1.0);
  Qp q;
  q.n = o.n;
  q.m = o.m;
  const int n = o.n, m = o.m;
  Mat G = Mat::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) G(i, j) = std::pow(0.9, i - j) * U(rng);
  q.H = G.transpose() * G + 0.05 * Mat::Identity(n, n);
  q.A = Mat::Zero(m, n);
  for (int i = 0; i < m; ++i) q.A.row(i) = G.row((i * 7 + 3) % n) + 0.1 * Vec::NullaryExpr(n, [&] { return U(rng); }).transpose();
  q.zstar = Vec::NullaryExpr(n, [&] { return U(rng); });
  Vec lam = Vec::Zero(n + m);
  q.lb.resize(n); q.ub.resize(n); q.lbA.resize(m); q.ubA.resize(m);
  Vec az = q.A * q.zstar;
  std::vector<int> perm_b(n), perm_r(m);
  for (int i = 0; i < n; ++i) perm_b[i] = i;
  for (int i = 0; i < m; ++i) perm_r[i] = i;
  std::shuffle(perm_b.begin(), perm_b.end(), rng);
  std::shuffle(perm_r.begin(), perm_r.end(), rng);
  for (int i = 0; i < n; ++i) { q.lb[i] = q.zstar[i] - P(rng); q.ub[i] = q.zstar[i] + P(rng); }
  for (int i = 0; i < m; ++i) { q.lbA[i] = az[i] - P(rng); q.ubA[i] = (i % 3 == 0) ? kInf : az[i] + P(rng); }
  int weak_left = o.weak;
  for (int k = 0; k < o.active_bounds; ++k) {
    int i = perm_b[k];
    bool upper = k % 2 == 0;
    double mult = weak_left > 0 ? 0.0 : P(rng);
    if (weak_left > 0) --weak_left;
    if (upper) { q.ub[i] = q.zstar[i]; lam[i] = mult; }
    else { q.lb[i] = q.zstar[i]; lam[i] = -mult; }
  }
  int nr = o.active_rows;
  for (int k = 0; k < nr; ++k) {
    int i = perm_r[k];
    double mult = weak_left > 0 ? 0.0 : P(rng);
    if (weak_left > 0) --weak_left;
    if (k < o.equalities) {
      q.lbA[i] = q.ubA[i] = az[i];
      lam[n + i] = U(rng);
    } else if (k % 2 == 0 || q.ubA[i] == kInf) {
      q.lbA[i] = az[i]; lam[n + i] = -mult;
    } else {
      q.ubA[i] = az[i]; lam[n + i] = mult;
    }
  }
  // linearly dependent active rows: row = sum of two active lower rows, active itself
  for (int k = 0; k < o.dependent; ++k) {
    int dst = perm_r[nr + k];
    int a = perm_r[(2 * k) % nr], b = perm_r[(2 * k + 1) % nr];
    q.A.row(dst) = q.A.row(a) + q.A.row(b);
    double v = q.A.row(dst).dot(q.zstar);
    q.lbA[dst] = v;
    q.ubA[dst] = v + 1.0;
    lam[n + dst] = 0;
    // keep the two source rows on their lower side with lower multipliers
    q.lbA[a] = q.A.row(a).dot(q.zstar); q.ubA[a] = kInf; lam[n + a] = -P(rng);
    q.lbA[b] = q.A.row(b).dot(q.zstar); q.ubA[b] = kInf; lam[n + b] = -P(rng);
  }
  q.g = -q.H * q.zstar - lam.head(n) - q.A.transpose() * lam.tail(m);
  return q;
}

void expect_kkt(const Qp& q, const rti_qp_workspace& w, double tol) {
  std::vector<rti_real> work(q.n + q.m);
  rti_qp_kkt k;
  rti_qp_kkt_residuals(q.n, q.m, q.H.data(), q.g.data(), q.A.data(), q.lb.data(), q.ub.data(),
                       q.lbA.data(), q.ubA.data(), w.z, w.lam, work.data(), &k);
  EXPECT_LE(k.primal, tol);
  EXPECT_LE(k.dual, tol);
  EXPECT_LE(k.comp, tol);
}

TEST(QpGenerated, KnownSolutionsNondegenerate) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    Options o;
    o.n = 10 + 7 * trial;
    o.m = 5 + 3 * trial;
    o.active_bounds = o.n / 5;
    o.active_rows = o.m / 3;
    o.equalities = trial % 3;
    Qp q = make_qp(rng, o);
    Solver s(q.n, q.m);
    ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(s.solve(q), RTI_QP_SOLVED) << "trial " << trial;
    EXPECT_EQ(s.w.solver, RTI_QP_SOLVER_ACTIVE_SET);
    EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
    expect_kkt(q, s.w, 1e-8);
  }
}

TEST(QpGenerated, DegenerateWeaklyActiveAndDependentRows) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    Options o;
    o.n = 30 + trial;
    o.m = 20;
    o.active_bounds = 6;
    o.active_rows = 6;
    o.weak = 2 + trial % 4;
    o.dependent = 1 + trial % 3;
    Qp q = make_qp(rng, o);
    Solver s(q.n, q.m);
    ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(s.solve(q), RTI_QP_SOLVED) << "trial " << trial;
    EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
    expect_kkt(q, s.w, 1e-7);
  }
}

TEST(QpGenerated, InfeasibleIsReported) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    Options o;
    o.n = 20 + trial;
    o.m = 10;
    Qp q = make_qp(rng, o);
    Qp bad = q;
    if (trial % 3 == 0) {
      // two rows that contradict: a z >= c + 1 and a z <= c
      bad.A.row(1) = bad.A.row(0);
      double v = bad.A.row(0).dot(q.zstar);
      bad.lbA[0] = v + 1; bad.ubA[0] = kInf;
      bad.lbA[1] = -kInf; bad.ubA[1] = v;
    } else if (trial % 3 == 1) {
      // sum of variables beyond what the bounds allow
      bad.A.row(2).setOnes();
      bad.lbA[2] = bad.ub.sum() + 1; bad.ubA[2] = kInf;
    } else {
      // inconsistent dependent equalities
      bad.A.row(3) = bad.A.row(4) + bad.A.row(5);
      for (int r : {4, 5}) bad.lbA[r] = bad.ubA[r] = bad.A.row(r).dot(q.zstar);
      bad.lbA[3] = bad.ubA[3] = bad.lbA[4] + bad.lbA[5] + 0.5;
    }
    Solver s(q.n, q.m);
    ASSERT_EQ(rti_qp_factor(&s.w, bad.H.data(), bad.A.data()), RTI_QP_SOLVED);
    EXPECT_EQ(s.solve(bad), RTI_QP_PRIMAL_INFEASIBLE) << "trial " << trial;
    // and the workspace still solves a feasible problem afterwards
    ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
    ASSERT_EQ(s.solve(q), RTI_QP_SOLVED);
    EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);
  }
  // lb > ub
  Options o;
  Qp q = make_qp(rng, o);
  Solver s(q.n, q.m);
  ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
  q.lb[0] = q.ub[0] + 1;
  EXPECT_EQ(s.solve(q), RTI_QP_PRIMAL_INFEASIBLE);
}

// a sequence of perturbed problems (new g and bounds each sample, as in the feedback
// phase) solved warm from the previous active set and cold; same answers, fewer iterations
void warm_vs_cold(int n, int m, int samples, bool refactor, bool print) {
  std::mt19937 rng(4);
  Options o;
  o.n = n;
  o.m = m;
  o.active_bounds = n / 6;
  o.active_rows = m / 3;
  Qp base = make_qp(rng, o);
  std::normal_distribution<double> N(0, 1);
  Solver warm(n, m), cold(n, m);
  ASSERT_EQ(rti_qp_factor(&warm.w, base.H.data(), base.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(rti_qp_factor(&cold.w, base.H.data(), base.A.data()), RTI_QP_SOLVED);
  long it_warm = 0, it_cold = 0;
  double t_warm = 0, t_cold = 0;
  for (int k = 0; k < samples; ++k) {
    Qp q = base;
    for (int i = 0; i < n; ++i) q.g[i] += 0.02 * N(rng) * (1 + std::fabs(base.g[i]));
    for (int i = 0; i < m; ++i) { double d = 0.01 * N(rng); q.lbA[i] += d; q.ubA[i] += d; }
    for (int i = 0; i < n; ++i) { double d = 0.01 * N(rng); q.lb[i] += d; q.ub[i] += d; }
    if (refactor) ASSERT_EQ(rti_qp_factor(&warm.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(warm.solve(q), RTI_QP_SOLVED);
    auto t1 = std::chrono::steady_clock::now();
    rti_qp_cold_start(&cold.w);
    ASSERT_EQ(cold.solve(q), RTI_QP_SOLVED);
    auto t2 = std::chrono::steady_clock::now();
    if (k == 0) continue;  // the first warm solve is a cold one
    t_warm += std::chrono::duration<double>(t1 - t0).count();
    t_cold += std::chrono::duration<double>(t2 - t1).count();
    it_warm += warm.w.iter;
    it_cold += cold.w.iter;
    EXPECT_LE((warm.z() - cold.z()).lpNorm<Eigen::Infinity>(), 1e-8) << "sample " << k;
    expect_kkt(q, warm.w, 1e-8);
    expect_kkt(q, cold.w, 1e-8);
  }
  if (print)
    std::printf("n=%d m=%d: %d samples, iterations warm %.1f cold %.1f per solve; time warm %.1f us cold %.1f us\n",
                n, m, samples - 1, double(it_warm) / (samples - 1), double(it_cold) / (samples - 1),
                1e6 * t_warm / (samples - 1), 1e6 * t_cold / (samples - 1));
  EXPECT_LT(it_warm, it_cold / 2);
}

TEST(QpWarmStart, SameAnswerFewerIterations) { warm_vs_cold(40, 20, 30, false, true); }
TEST(QpWarmStart, RefactorKeepsActiveSet) { warm_vs_cold(40, 20, 30, true, false); }
TEST(QpWarmStart, CondensedMpcSize160x60) { warm_vs_cold(160, 60, 40, false, true); }

TEST(QpBadInput, NanInfRejectedAndNextSolveWorks) {
  std::mt19937 rng(5);
  Options o;
  Qp q = make_qp(rng, o);
  Solver s(q.n, q.m);
  ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(s.solve(q), RTI_QP_SOLVED);
  const int nact = s.w.nact;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_bad = [&](Qp b) {
    EXPECT_EQ(s.solve(b), RTI_QP_BAD_INPUT);
    EXPECT_EQ(s.w.nact, nact);
    EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);  // untouched
  };
  { Qp b = q; b.g[3] = nan; expect_bad(b); }
  { Qp b = q; b.g[0] = kInf; expect_bad(b); }
  { Qp b = q; b.lb[2] = nan; expect_bad(b); }
  { Qp b = q; b.ub[1] = -kInf; expect_bad(b); }
  { Qp b = q; b.lbA[0] = kInf; expect_bad(b); }
  { Qp b = q; b.ubA[4] = nan; expect_bad(b); }
  ASSERT_EQ(s.solve(q), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.iter, 0);  // warm start from the kept active set: nothing to change
  EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);
  // NaN in H or A: factor refuses, the old factorisation stays usable? No: factor is
  // atomic only for the check; a refused factor leaves the previous one in place.
  Qp b = q;
  b.H(0, 0) = nan;
  EXPECT_EQ(rti_qp_factor(&s.w, b.H.data(), b.A.data()), RTI_QP_BAD_INPUT);
  ASSERT_EQ(s.solve(q), RTI_QP_SOLVED);
  EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(QpStatus, NotFactoredAndIterationCap) {
  std::mt19937 rng(6);
  Options o;
  o.active_bounds = 10;
  o.active_rows = 8;
  Qp q = make_qp(rng, o);
  Solver s(q.n, q.m);
  EXPECT_EQ(s.solve(q), RTI_QP_NOT_FACTORED);
  ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
  s.w.settings.max_iter = 3;
  EXPECT_EQ(s.solve(q), RTI_QP_MAX_ITER);
  EXPECT_LE(s.w.iter, 3);
  s.w.settings.max_iter = 1000;
  rti_qp_cold_start(&s.w);
  EXPECT_EQ(s.solve(q), RTI_QP_SOLVED);
  EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);
  // indefinite H without proximal mode
  Qp ind = q;
  ind.H(0, 0) = -1;
  s.w.settings.prox = 0;
  EXPECT_EQ(rti_qp_factor(&s.w, ind.H.data(), ind.A.data()), RTI_QP_NOT_POSDEF);
}

TEST(QpProximal, SingularHessianLp) {
  // LP-like: H = 0 on half of the variables, solved by the proximal loop
  std::mt19937 rng(7);
  Options o;
  o.n = 30;
  o.m = 30;
  o.active_bounds = 12;
  o.active_rows = 18;  // 30 active: a vertex, unique solution even where H is singular
  Qp q = make_qp(rng, o);
  Vec lamfull = -(q.H * q.zstar + q.g);  // = lam_b + A' lam_A
  Mat Hs = Mat::Zero(q.n, q.n);
  Hs.topLeftCorner(10, 10) = q.H.topLeftCorner(10, 10);
  q.g = -Hs * q.zstar - lamfull;
  q.H = Hs;
  Solver s(q.n, q.m);
  ASSERT_EQ(rti_qp_factor(&s.w, q.H.data(), q.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(s.solve(q), RTI_QP_SOLVED);
  EXPECT_EQ(s.w.solver, RTI_QP_SOLVER_PROXIMAL);
  EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-6);
  expect_kkt(q, s.w, 1e-7);
}

TEST(QpIpm, AgreesWithActiveSet) {
  std::mt19937 rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    Options o;
    o.n = 20 + 10 * trial;
    o.m = 15;
    o.equalities = trial % 2;
    Qp q = make_qp(rng, o);
    std::vector<rti_real> buf(RTI_QP_IPM_WORKSPACE_REALS(q.n, q.m));
    rti_qp_ipm_workspace w;
    ASSERT_EQ(rti_qp_ipm_init(&w, q.n, q.m, buf.data()), RTI_QP_SOLVED);
    ASSERT_EQ(rti_qp_ipm_solve(&w, q.H.data(), q.g.data(), q.A.data(), q.lb.data(), q.ub.data(),
                               q.lbA.data(), q.ubA.data()), RTI_QP_SOLVED);
    Vec z = Eigen::Map<Vec>(w.z, q.n);
    EXPECT_LE((z - q.zstar).lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
  }
}

// Only H's lower triangle (row-major) is read: the condensing writes one half of its
// Hessian and leaves the other as it was. A NaN in every entry above the diagonal must
// change nothing, in either solver, and no status.
TEST(QpLowerTriangle, UpperHalfIsNeverRead) {
  std::mt19937 rng(9);
  Options o;
  o.active_bounds = 6;
  o.active_rows = 5;
  Qp q = make_qp(rng, o);
  Qp b = q;
  for (int i = 0; i < q.n; ++i)
    for (int j = i + 1; j < q.n; ++j) b.H(i, j) = std::numeric_limits<double>::quiet_NaN();
  Solver s(q.n, q.m);
  ASSERT_EQ(rti_qp_factor(&s.w, b.H.data(), b.A.data()), RTI_QP_SOLVED);
  ASSERT_EQ(s.solve(b), RTI_QP_SOLVED);
  EXPECT_LE((s.z() - q.zstar).lpNorm<Eigen::Infinity>(), 1e-8);
  std::vector<rti_real> buf(RTI_QP_IPM_WORKSPACE_REALS(q.n, q.m));
  rti_qp_ipm_workspace w;
  ASSERT_EQ(rti_qp_ipm_init(&w, q.n, q.m, buf.data()), RTI_QP_SOLVED);
  ASSERT_EQ(rti_qp_ipm_solve(&w, b.H.data(), b.g.data(), b.A.data(), b.lb.data(), b.ub.data(),
                             b.lbA.data(), b.ubA.data()), RTI_QP_SOLVED);
  EXPECT_LE((Eigen::Map<Vec>(w.z, q.n) - q.zstar).lpNorm<Eigen::Infinity>(), 1e-6);
  // and the lower triangle is still checked
  b.H(q.n - 1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rti_qp_factor(&s.w, b.H.data(), b.A.data()), RTI_QP_BAD_INPUT);
}

}  // namespace
