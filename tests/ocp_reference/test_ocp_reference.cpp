// The generated NMPC solver pendulum_swingup (models/pendulum.rti, template
// generator/kernels/templates/ocp_rti.c) against two independent references:
//
//  1. RtiConvergesToCeresOptimum: prepare + feedback repeated with the same x0 and no
//     shift is SQP (Gauss-Newton, full steps) on one fixed problem; its limit must be the
//     optimum of that discretised OCP. Reference: Ceres on the single-shooting
//     least-squares form (the 40 controls as the only unknowns, bounds on them), the
//     states simulated by an implicit-midpoint (Gauss-Legendre 1) integrator written
//     here on the hand-derived physics of tests/models/reference_physics.hpp, its stage
//     equation solved to full precision on Jets.
//  2. CondensedStepMatchesSparseKkt: one prepare at an arbitrary trajectory guess; the
//     condensed QP step (qp.z) must equal the solution of the uncondensed, sparse
//     multiple-shooting equality-constrained QP built from the solver's linearisation
//     (A_k, B_k, xend_k) and Gauss-Newton blocks rebuilt from the cost definition,
//     solved with UMFPACK.
//  3. CondensedStepMatchesSparseKktCrane: the same on the crane (crane_nmpc), whose
//     condensed Hessian is well conditioned, at 1e-9 relative forward agreement.
#include <gtest/gtest.h>

#include <ceres/ceres.h>
#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "crane_nmpc.h"
#include "pendulum_swingup.h"
#include "reference_physics.hpp"

namespace {

constexpr int NX = PENDULUM_SWINGUP_NX;
constexpr int NU = PENDULUM_SWINGUP_NU;
constexpr int NV = PENDULUM_SWINGUP_NV;  // control + slack of the soft p bound
constexpr int N = PENDULUM_SWINGUP_N;
constexpr double T_HORIZON = 2.0;
constexpr int STEPS = 2;  // integrator gl1 steps 2
// stage weight diag(10, 10, 0.1, 0.1, 0.01) on [p, theta, v, omega, F] (models/pendulum.rti)
constexpr double WX[NX] = {10.0, 10.0, 0.1, 0.1};
constexpr double WU = 0.01;
constexpr double F_MAX = 40.0;

using Solver = pendulum_swingup_solver;

std::unique_ptr<Solver> make_solver() {
  auto s = std::make_unique<Solver>();
  EXPECT_EQ(pendulum_swingup_init(s.get()), PENDULUM_SWINGUP_SOLVED);
  // the stage weight the generator emitted is the one this test assumes
  for (int i = 0; i < NX + NU; ++i)
    for (int j = 0; j < NX + NU; ++j) {
      const double w = i != j ? 0.0 : (i < NX ? WX[i] : WU);
      EXPECT_EQ(s->W[i + (NX + NU) * j], w) << i << "," << j;
    }
  return s;
}

// One implicit-midpoint step x1 = x0 + h f((x0 + x1)/2, u), written as the Gauss-Legendre
// 1 stage equation K = f(x0 + h/2 K, u), x1 = x0 + h K, solved by fixed-point iteration
// (contraction factor about h/2 * |df/dx| ~ 0.2 here) until the value part stops changing,
// plus some more sweeps so the derivative parts (which converge at the same rate) settle.
inline double scalar_part(double v) { return v; }
template <class S, int K>
double scalar_part(const ceres::Jet<S, K>& v) { return v.a; }

template <class T>
void midpoint_step(const T* x0, const T& u, double h, T* x1) {
  T K[NX], xs[NX], Kn[NX];
  rtigen::reference::pendulum_rhs(x0, &u, K);
  int settled = 0;
  for (int it = 0; it < 200 && settled < 8; ++it) {
    for (int i = 0; i < NX; ++i) xs[i] = x0[i] + (0.5 * h) * K[i];
    rtigen::reference::pendulum_rhs(xs, &u, Kn);
    double change = 0.0;
    for (int i = 0; i < NX; ++i) {
      change = std::max(change, std::abs(scalar_part(Kn[i] - K[i])));
      K[i] = Kn[i];
    }
    settled = change == 0.0 ? settled + 1 : (change < 1e-15 ? settled + 1 : 0);
  }
  for (int i = 0; i < NX; ++i) x1[i] = x0[i] + h * K[i];
}

template <class T>
void simulate(const double* x0, const T* u, T* X /* (N+1) x NX */) {
  const double h = T_HORIZON / N / STEPS;
  for (int i = 0; i < NX; ++i) X[i] = T(x0[i]);
  for (int k = 0; k < N; ++k) {
    T xc[NX], xn[NX];
    for (int i = 0; i < NX; ++i) xc[i] = X[k * NX + i];
    for (int s = 0; s < STEPS; ++s) {
      midpoint_step(xc, u[k], h, xn);
      for (int i = 0; i < NX; ++i) xc[i] = xn[i];
    }
    for (int i = 0; i < NX; ++i) X[(k + 1) * NX + i] = xc[i];
  }
}

// Single-shooting residuals: per stage sqrt(W) [x_k; u_k] (yref = 0), terminal L' x_N
// with WN = L L' (so |L' x|^2 = x' WN x); Ceres minimises 1/2 |r|^2 like the solver.
struct ShootingCost {
  double x0[NX];
  double LT[NX * NX];  // L' row-major: LT[i*NX + j] = L(j, i)
  template <class T>
  bool operator()(const T* u, T* r) const {
    T X[(N + 1) * NX];
    simulate(x0, u, X);
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < NX; ++i) r[k * (NX + NU) + i] = std::sqrt(WX[i]) * X[k * NX + i];
      r[k * (NX + NU) + NX] = std::sqrt(WU) * u[k];
    }
    for (int i = 0; i < NX; ++i) {
      T acc(0.0);
      for (int j = 0; j < NX; ++j) acc += LT[i * NX + j] * X[N * NX + j];
      r[N * (NX + NU) + i] = acc;
    }
    return true;
  }
};
constexpr int NRES = N * (NX + NU) + NX;

// Lower Cholesky factor of the symmetric positive definite n x n column-major matrix.
std::vector<double> cholesky(const double* A, int n) {
  std::vector<double> L(n * n, 0.0);
  for (int j = 0; j < n; ++j) {
    double d = A[j + n * j];
    for (int k = 0; k < j; ++k) d -= L[j + n * k] * L[j + n * k];
    EXPECT_GT(d, 0.0);
    L[j + n * j] = std::sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      double v = A[i + n * j];
      for (int k = 0; k < j; ++k) v -= L[i + n * k] * L[j + n * k];
      L[i + n * j] = v / L[j + n * j];
    }
  }
  return L;
}

TEST(OcpReference, RtiConvergesToCeresOptimum) {
  // theta = 0.3 rad, the rest 0. The force bounds |F| <= 40 are INACTIVE at the optimum
  // (max |F| = 28.3, checked below; Ceres still carries them), p stays well inside
  // |p| <= 2 so the soft bound is inactive too (checked) and is left out of the Ceres
  // problem. A case with an active force bound (theta = 0.45: u_0 = -40 after 31 SQP
  // iterations) is not used: Ceres' bound-constrained LM on the single-shooting form did
  // not reach the optimum there (stuck 0.27 N away after 500 iterations from the SQP
  // limit + 0.2 N, or in other local minima from farther away).
  const double x0[NX] = {0.0, 0.3, 0.0, 0.0};
  auto s = make_solver();
  ASSERT_EQ(pendulum_swingup_set_state_guess(s.get(), -1, x0), PENDULUM_SWINGUP_SOLVED);

  std::vector<double> u_prev(N, 0.0), u_rti(N);
  int iterations = 0;
  double last_change = 0.0;
  for (iterations = 1; iterations <= 100; ++iterations) {
    ASSERT_EQ(pendulum_swingup_prepare(s.get()), PENDULUM_SWINGUP_SOLVED) << iterations;
    double u0[NV];
    ASSERT_EQ(pendulum_swingup_feedback(s.get(), x0, u0), PENDULUM_SWINGUP_SOLVED) << iterations;
    last_change = 0.0;
    for (int k = 0; k < N; ++k) {
      u_rti[k] = pendulum_swingup_get_control(s.get(), k)[0];
      last_change = std::max(last_change, std::abs(u_rti[k] - u_prev[k]));
    }
    u_prev = u_rti;
    if (last_change < 1e-13) break;
  }
  ASSERT_LE(iterations, 100) << "RTI (SQP) did not converge, last change " << last_change;
  double max_p = 0.0, max_slack = 0.0;
  for (int k = 0; k <= N; ++k) max_p = std::max(max_p, std::abs(pendulum_swingup_get_state(s.get(), k)[0]));
  for (int k = 0; k < N; ++k) max_slack = std::max(max_slack, std::abs(s->u[k * NV + NU]));
  int n_at_bound = 0;
  for (int k = 0; k < N; ++k) n_at_bound += std::abs(u_rti[k]) >= F_MAX - 1e-9;
  std::printf("RTI/SQP: %d iterations, last max|du| %.3e, max|p| %.4f, max slack %.2e, "
              "%d of %d controls on |F| = 40, u_0 = %.6f\n",
              iterations, last_change, max_p, max_slack, n_at_bound, N, u_rti[0]);
  EXPECT_LT(max_p, 1.5) << "the soft bound on p would not be inactive";
  EXPECT_EQ(max_slack, 0.0);
  EXPECT_EQ(n_at_bound, 0) << "the case was chosen for inactive control bounds";

  // Ceres on the single-shooting problem, from u = 0.
  auto cost = std::make_unique<ShootingCost>();
  for (int i = 0; i < NX; ++i) cost->x0[i] = x0[i];
  const std::vector<double> L = cholesky(s->WN, NX);
  for (int i = 0; i < NX; ++i)
    for (int j = 0; j < NX; ++j) cost->LT[i * NX + j] = L[j + NX * i];
  // Ceres is a local method on a nonconvex problem: from u = 0 (the pendulum falling
  // over for the whole horizon) it stops in another local minimum; we start it from the
  // RTI limit perturbed by several newtons on every interval instead, so that it has to
  // find the minimum itself.
  auto solve_ceres = [&](std::vector<double>& u, const char* what) {
    ceres::Problem problem;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ShootingCost, NRES, N>(
                                 new ShootingCost(*cost)),
                             nullptr, u.data());
    for (int k = 0; k < N; ++k) {
      problem.SetParameterLowerBound(u.data(), k, -F_MAX);
      problem.SetParameterUpperBound(u.data(), k, F_MAX);
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = 500;
    opt.function_tolerance = 1e-16;
    opt.gradient_tolerance = 1e-16;
    opt.parameter_tolerance = 1e-16;
    ceres::Solver::Summary summary;
    ceres::Solve(opt, &problem, &summary);
    std::printf("Ceres from %s: %s, %d iterations, cost %.12e\n", what, summary.message.c_str(),
                static_cast<int>(summary.iterations.size()), summary.final_cost);
    EXPECT_TRUE(summary.IsSolutionUsable());
    return summary.final_cost;
  };
  std::vector<double> u_zero(N, 0.0);
  solve_ceres(u_zero, "u = 0");
  std::vector<double> u_ceres(N);
  for (int k = 0; k < N; ++k)
    u_ceres[k] = std::clamp(u_rti[k] + 5.0 * std::sin(0.7 * k + 0.3), -F_MAX, F_MAX);
  const double ceres_cost = solve_ceres(u_ceres, "the RTI limit + 5 sin(0.7 k + 0.3)");
  {
    std::vector<double> r(NRES);
    double c_rti = 0.0;
    (*cost)(u_rti.data(), r.data());
    for (double v : r) c_rti += 0.5 * v * v;
    std::printf("single-shooting cost at the RTI limit %.12e (Ceres %.12e)\n", c_rti, ceres_cost);
  }
  double max_du = 0.0, max_u = 0.0;
  for (int k = 0; k < N; ++k) {
    max_du = std::max(max_du, std::abs(u_rti[k] - u_ceres[k]));
    max_u = std::max(max_u, std::abs(u_ceres[k]));
  }
  // the solver's own converged state trajectory against the reference simulation
  std::vector<double> X((N + 1) * NX);
  simulate(x0, u_rti.data(), X.data());
  double max_dx = 0.0;
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < NX; ++i)
      max_dx = std::max(max_dx, std::abs(pendulum_swingup_get_state(s.get(), k)[i] - X[k * NX + i]));
  const double rel = max_du / std::max(1.0, max_u);
  std::printf("RTI vs Ceres: max|du| %.3e (relative %.3e), max|u| %.3f; solver states vs "
              "reference simulation of its controls: max|dx| %.3e\n",
              max_du, rel, max_u, max_dx);
  EXPECT_LT(max_dx, 1e-10);
  EXPECT_LT(rel, 1e-6);
}

// ---------------------------------------------------------------------------------------
// Sparse KKT reference for one condensed QP step.
struct Triplets {
  std::vector<int> i, j;
  std::vector<double> v;
  void add(int r, int c, double x) {
    if (x == 0.0) return;
    i.push_back(r);
    j.push_back(c);
    v.push_back(x);
  }
};

// What the sparse reference needs of one solver after prepare + feedback: its
// linearisation (A_k, B_k column-major, xend_k), the linearisation point (x_k, and per
// stage NV values of which the first NU are the controls), the measured x0, the terminal
// weight WN, the condensed QP (Hc column-major NZ x NZ, its upper triangle; g after
// feedback, qp.z) and the new state plan. The cost is rebuilt from its definition, not read from the solver:
// stage residual [x; u] - [xref; uref] with diagonal weight diag(wx, wu), terminal
// residual x - xrefN with weight WN.
template <int NX, int NU, int NV, int N, int NZ>  // NZ: the QP's variables (terminal slacks last)
struct KktInput {
  const double *A, *B, *xend, *WN;
  const double *xlin, *ulin, *x0;
  const double *wx, *wu, *xref, *uref, *xrefN;
  const double *Hc, *g, *z, *xnew;
};

struct KktResult {
  int n = 0, nz = 0;
  double kkt_res = 0.0;  // max-norm residual of the UMFPACK solve
  double max_d = 0.0;    // max |qp.z - du_sparse| over the controls
  double max_z = 0.0;    // max |du_sparse|
  double max_dxs = 0.0;  // max |x_new - (x_lin + dx_sparse)|
  double max_dx = 0.0;   // max |dx_sparse|
  double cond_h = 0.0;   // cond_2 of Hc restricted to the controls
  double dense_vs_sparse = 0.0, dense_vs_qp = 0.0;  // dense LDLT of that Hc
  double g_zero = 0.0, g_qp = 0.0, g_sparse = 0.0;  // reduced gradient max-norms
};

// Unknowns w = [dx_0 .. dx_N (NX each), du_0 .. du_{N-1} (NU each)], then multipliers of
// the NX (N+1) equality rows:  dx_0 = x0 - x_0,
//   A_k dx_k + B_k du_k - dx_{k+1} = -(xend_k - x_{k+1}).
// Cost 1/2 sum (dx_k' Q dx_k + du_k' R du_k) + q_k' dx_k + r_k' du_k
//      + 1/2 dx_N' WN dx_N + qN' dx_N, with Q = diag(wx), R = diag(wu),
// q = wx (x_k - xref), r = wu (u_k - uref), qN = WN (x_N - xrefN); S = 0.
// Only the N NU control variables of the condensed QP are compared (slack variables, if
// any, are the caller's business).
template <int NX, int NU, int NV, int N, int NZ>
void sparse_kkt_step(const KktInput<NX, NU, NV, N, NZ>& in, KktResult& out) {
  const int nw = (N + 1) * NX + N * NU, ne = (N + 1) * NX, n = nw + ne;
  auto ix = [](int k, int i) { return k * NX + i; };
  auto iu = [](int k, int i) { return (N + 1) * NX + k * NU + i; };
  Triplets T;
  std::vector<double> rhs(n, 0.0);
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NX; ++i) {
      T.add(ix(k, i), ix(k, i), in.wx[i]);
      rhs[ix(k, i)] = -in.wx[i] * (in.xlin[k * NX + i] - in.xref[i]);
    }
    for (int j = 0; j < NU; ++j) {
      T.add(iu(k, j), iu(k, j), in.wu[j]);
      rhs[iu(k, j)] = -in.wu[j] * (in.ulin[k * NV + j] - in.uref[j]);
    }
  }
  for (int i = 0; i < NX; ++i) {
    double qN = 0.0;
    for (int j = 0; j < NX; ++j) {
      T.add(ix(N, i), ix(N, j), in.WN[i + NX * j]);
      qN += in.WN[i + NX * j] * (in.xlin[N * NX + j] - in.xrefN[j]);
    }
    rhs[ix(N, i)] = -qN;
  }
  auto eq = [&](int r, int c, double v) {  // constraint row r (0..ne-1) on unknown c
    T.add(nw + r, c, v);
    T.add(c, nw + r, v);
  };
  for (int i = 0; i < NX; ++i) {
    eq(i, ix(0, i), 1.0);
    rhs[nw + i] = in.x0[i] - in.xlin[i];
  }
  for (int k = 0; k < N; ++k) {
    const double* A = in.A + k * NX * NX;
    const double* B = in.B + k * NX * NU;
    for (int i = 0; i < NX; ++i) {
      const int r = (k + 1) * NX + i;
      for (int j = 0; j < NX; ++j) eq(r, ix(k, j), A[i + NX * j]);
      for (int j = 0; j < NU; ++j) eq(r, iu(k, j), B[i + NX * j]);
      eq(r, ix(k + 1, i), -1.0);
      rhs[nw + r] = -(in.xend[k * NX + i] - in.xlin[(k + 1) * NX + i]);
    }
  }
  const int nz = static_cast<int>(T.v.size());
  std::vector<int> Ap(n + 1), Ai(nz);
  std::vector<double> Ax(nz);
  ASSERT_EQ(umfpack_di_triplet_to_col(n, n, nz, T.i.data(), T.j.data(), T.v.data(), Ap.data(),
                                      Ai.data(), Ax.data(), nullptr),
            UMFPACK_OK);
  void *symbolic = nullptr, *numeric = nullptr;
  ASSERT_EQ(umfpack_di_symbolic(n, n, Ap.data(), Ai.data(), Ax.data(), &symbolic, nullptr, nullptr),
            UMFPACK_OK);
  ASSERT_EQ(umfpack_di_numeric(Ap.data(), Ai.data(), Ax.data(), symbolic, &numeric, nullptr, nullptr),
            UMFPACK_OK);
  std::vector<double> sol(n, 0.0);
  double info[UMFPACK_INFO];
  const int st = umfpack_di_solve(UMFPACK_A, Ap.data(), Ai.data(), Ax.data(), sol.data(),
                                  rhs.data(), numeric, nullptr, info);
  umfpack_di_free_symbolic(&symbolic);
  umfpack_di_free_numeric(&numeric);
  ASSERT_EQ(st, UMFPACK_OK);
  out.n = n;
  out.nz = nz;
  // residual of the sparse solve itself (matrix-free from the triplets)
  std::vector<double> res(rhs);
  for (int t = 0; t < nz; ++t) res[T.i[t]] -= T.v[t] * sol[T.j[t]];
  out.kkt_res = 0.0;
  for (double v : res) out.kkt_res = std::max(out.kkt_res, std::abs(v));

  out.max_d = out.max_z = out.max_dxs = out.max_dx = 0.0;
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < NU; ++j) {
      out.max_d = std::max(out.max_d, std::abs(in.z[k * NV + j] - sol[iu(k, j)]));
      out.max_z = std::max(out.max_z, std::abs(sol[iu(k, j)]));
    }
  // the new state plan of the solver is x_k + dx_k of the same QP
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < NX; ++i) {
      out.max_dxs = std::max(out.max_dxs,
                             std::abs(in.xnew[k * NX + i] - (in.xlin[k * NX + i] + sol[ix(k, i)])));
      out.max_dx = std::max(out.max_dx, std::abs(sol[ix(k, i)]));
    }
  {
    // diagnostics: the solver's condensed Hessian on the control variables, solved densely
    constexpr int M = N * NU;
    auto iz = [](int a) { return (a / NU) * NV + a % NU; };  // control a -> QP variable
    Eigen::MatrixXd H(M, M);
    Eigen::VectorXd g(M);
    for (int a = 0; a < M; ++a) {
      g(a) = in.g[iz(a)];
      for (int b = 0; b < M; ++b)  // Hc holds its upper triangle (column-major)
        H(a, b) = a <= b ? in.Hc[iz(a) + NZ * iz(b)] : in.Hc[iz(b) + NZ * iz(a)];
    }
    Eigen::VectorXd zd = H.ldlt().solve(-g);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(H);
    out.dense_vs_sparse = out.dense_vs_qp = 0.0;
    for (int a = 0; a < M; ++a) {
      out.dense_vs_sparse = std::max(out.dense_vs_sparse, std::abs(zd(a) - sol[iu(a / NU, a % NU)]));
      out.dense_vs_qp = std::max(out.dense_vs_qp, std::abs(zd(a) - in.z[iz(a)]));
    }
    out.cond_h = svd.singularValues()(0) / svd.singularValues()(M - 1);
  }
  // Backward check: the reduced gradient of the sparse QP (forward dynamics, backward
  // adjoints) at a control step du; zero at the exact solution.
  auto reduced_gradient = [&](auto du_of) {
    std::vector<double> dx((N + 1) * NX), lam(NX), lam2(NX);
    for (int i = 0; i < NX; ++i) dx[i] = in.x0[i] - in.xlin[i];
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < NX; ++i) {
        double v = in.xend[k * NX + i] - in.xlin[(k + 1) * NX + i];
        for (int j = 0; j < NU; ++j) v += in.B[k * NX * NU + i + NX * j] * du_of(k, j);
        for (int j = 0; j < NX; ++j) v += in.A[k * NX * NX + i + NX * j] * dx[k * NX + j];
        dx[(k + 1) * NX + i] = v;
      }
    for (int i = 0; i < NX; ++i) {
      lam[i] = 0.0;
      for (int j = 0; j < NX; ++j)
        lam[i] += in.WN[i + NX * j] * (dx[N * NX + j] + in.xlin[N * NX + j] - in.xrefN[j]);
    }
    double gmax = 0.0;
    for (int k = N - 1; k >= 0; --k) {
      for (int j = 0; j < NU; ++j) {
        double gk = in.wu[j] * (in.ulin[k * NV + j] + du_of(k, j) - in.uref[j]);
        for (int i = 0; i < NX; ++i) gk += in.B[k * NX * NU + i + NX * j] * lam[i];
        gmax = std::max(gmax, std::abs(gk));
      }
      for (int j = 0; j < NX; ++j) {
        lam2[j] = in.wx[j] * (in.xlin[k * NX + j] + dx[k * NX + j] - in.xref[j]);
        for (int i = 0; i < NX; ++i) lam2[j] += in.A[k * NX * NX + i + NX * j] * lam[i];
      }
      lam = lam2;
    }
    return gmax;
  };
  out.g_zero = reduced_gradient([](int, int) { return 0.0; });
  out.g_qp = reduced_gradient([&](int k, int j) { return in.z[k * NV + j]; });
  out.g_sparse = reduced_gradient([&](int k, int j) { return sol[iu(k, j)]; });
}

void print_kkt(const char* what, const KktResult& r) {
  const double rel = r.max_d / std::max(1.0, r.max_z);
  std::printf("%s: cond(Hc on the controls) %.3e; dense LDLT of the condensed QP vs sparse %.3e, "
              "vs qp.z %.3e\n",
              what, r.cond_h, r.dense_vs_sparse, r.dense_vs_qp);
  std::printf("%s: KKT %d x %d, %d nonzeros, UMFPACK residual %.2e; condensed vs sparse: max|du| "
              "%.3e (relative %.3e, max|du| %.4f), new states max|dx| %.3e (max|dx| %.4f)\n",
              what, r.n, r.n, r.nz, r.kkt_res, r.max_d, rel, r.max_z, r.max_dxs, r.max_dx);
  std::printf("%s: reduced gradient max-norm: at du = 0 %.3e, at qp.z %.3e (relative %.3e), at "
              "the sparse solution %.3e (relative %.3e)\n",
              what, r.g_zero, r.g_qp, r.g_qp / r.g_zero, r.g_sparse, r.g_sparse / r.g_zero);
}

TEST(OcpReference, CondensedStepMatchesSparseKkt) {
  auto s = make_solver();
  // an arbitrary trajectory guess inside the bounds (|F| < 40, |p| < 2), not a trajectory
  // of the dynamics, so the defects xend_k - x_{k+1} are non-zero
  for (int k = 0; k <= N; ++k) {
    const double xk[NX] = {0.3 * std::sin(0.21 * k), 0.25 * std::cos(0.17 * k) - 0.1,
                           0.4 * std::sin(0.13 * k + 1.0), 0.5 * std::cos(0.29 * k)};
    ASSERT_EQ(pendulum_swingup_set_state_guess(s.get(), k, xk), PENDULUM_SWINGUP_SOLVED);
  }
  for (int k = 0; k < N; ++k) {
    const double uk[NU] = {3.0 * std::sin(0.37 * k + 0.5)};
    ASSERT_EQ(pendulum_swingup_set_control_guess(s.get(), k, uk), PENDULUM_SWINGUP_SOLVED);
  }
  ASSERT_EQ(pendulum_swingup_prepare(s.get()), PENDULUM_SWINGUP_SOLVED);
  // keep copies of the linearisation point (feedback overwrites x, u with the new plan)
  const std::vector<double> xlin(s->x, s->x + (N + 1) * NX), ulin(s->u, s->u + N * NV);
  double x0[NX];
  for (int i = 0; i < NX; ++i) x0[i] = xlin[i] + 0.01 * (i + 1);
  double u0[NV];
  ASSERT_EQ(pendulum_swingup_feedback(s.get(), x0, u0), PENDULUM_SWINGUP_SOLVED);

  // Active set. The QP variable of each stage's slack (soft bound on p) has gradient
  // l2*s + l1 = 100 > 0 at s = 0 and no coupling while the p rows are inactive, so its
  // bound s >= 0 is necessarily active: the expected active set is exactly those N + 1
  // slack lower bounds (the stages' and node N's) (the "empty" active set of the hard part), none of the force
  // bounds and none of the p rows.
  int n_other = 0, n_slack = 0;
  for (int a = 0; a < s->qp.nact; ++a) {
    const int c = s->qp.act[a];
    const bool terminal_slack = c >= N * NV && c < PENDULUM_SWINGUP_NZ;  // node N's (p)
    if (c < PENDULUM_SWINGUP_NZ && (terminal_slack || c % NV == NU) && s->qp.side[a] == 1)
      ++n_slack;
    else
      ++n_other;
  }
  std::printf("QP active set: %d entries, %d slack lower bounds, %d others; %d QP iterations\n",
              static_cast<int>(s->qp.nact), n_slack, n_other, static_cast<int>(s->qp_iterations));
  ASSERT_EQ(n_other, 0) << "a force bound or p row is active; move the guess";
  for (int k = 0; k < N; ++k) EXPECT_EQ(s->qp.z[k * NV + NU], -ulin[k * NV + NU]);

  // the cost: stage residual [x; u] with yref = 0, terminal x with yrefN = 0
  const double zero[NX] = {0.0, 0.0, 0.0, 0.0};
  const double wu[NU] = {WU};
  const KktInput<NX, NU, NV, N, PENDULUM_SWINGUP_NZ> in{s->A,  s->B,    s->xend, s->WN,   xlin.data(), ulin.data(),
                                   x0,    WX,      wu,      zero,    zero,        zero,
                                   s->Hc, s->g,    s->qp.z, s->x};
  KktResult r;
  ASSERT_NO_FATAL_FAILURE(sparse_kkt_step(in, r));
  print_kkt("pendulum", r);
  const double max_d = r.max_d, max_z = r.max_z, max_dxs = r.max_dxs, cond_h = r.cond_h;
  const double g_zero = r.g_zero, g_qp = r.g_qp;
  const double rel = max_d / std::max(1.0, max_z);
  EXPECT_GT(max_z, 1e-2) << "trivial step";
  // Forward agreement. The brief asked for 1e-9 relative; it is not attainable here: the
  // condensed Hessian on the forces has cond ~ 6e7 (unstable upright dynamics over 2 s,
  // terminal Riccati weight ~ 475 against R = 0.01), so any solution through it carries
  // a relative error ~ cond * eps ~ 1e-8, and a dense LDLT of the very same Hc lands as
  // far from UMFPACK as qp.z does (printed above). Tolerance: 10 cond(Hc) eps.
  // (CondensedStepMatchesSparseKktCrane makes the 1e-9 check on a well-conditioned QP.)
  const double tol_fwd = std::max(1e-9, 10.0 * cond_h * 2.220446049250313e-16);
  EXPECT_LT(rel, tol_fwd);
  EXPECT_LT(max_dxs, tol_fwd * std::max(1.0, max_z));
  // Backward agreement at the brief's 1e-9: qp.z is the exact step of the sparse QP up to a
  // reduced-gradient residual of 1e-9 of the initial one.
  EXPECT_LT(g_qp / g_zero, 1e-9);
}

// The same comparison on the crane (models/crane.rti, crane_nmpc: 6 states, 2 controls,
// 10 intervals over 1 s), whose condensed Hessian is well conditioned, so the forward
// agreement is asserted at 1e-9 relative without a conditioning allowance. Hard bounds:
// |uC|, |uL| <= 10 (simple QP bounds) and xL in [0.4, 1.2] on every stage and at the end
// (QP rows); no slacks. The guess and x0 are chosen so that none of them is active.
TEST(OcpReference, CondensedStepMatchesSparseKktCrane) {
  constexpr int CX = CRANE_NMPC_NX, CU = CRANE_NMPC_NU, CV = CRANE_NMPC_NV, CN = CRANE_NMPC_N;
  static_assert(CRANE_NMPC_NS == 0 && CV == CU, "crane_nmpc has no slacks");
  static_assert(CX == 6 && CU == 2 && CN == 10, "crane_nmpc sizes");
  // stage weight diag(10, 0.1, 10, 0.1, 1, 0.1, 0.01, 0.01) on [xC, vC, xL, vL, theta,
  // omega, uC, uL], references [0.5, 0, 0.8, 0, 0, 0, 0, 0] (models/crane.rti)
  const double wx[CX] = {10.0, 0.1, 10.0, 0.1, 1.0, 0.1}, wu[CU] = {0.01, 0.01};
  const double xref[CX] = {0.5, 0.0, 0.8, 0.0, 0.0, 0.0}, uref[CU] = {0.0, 0.0};
  auto s = std::make_unique<crane_nmpc_solver>();
  ASSERT_EQ(crane_nmpc_init(s.get()), CRANE_NMPC_SOLVED);
  constexpr int NYC = CRANE_NMPC_NY, NYNC = CRANE_NMPC_NYN;
  static_assert(NYC == CX + CU && NYNC == CX, "stage residual [x; u], terminal x");
  for (int i = 0; i < NYC; ++i)
    for (int j = 0; j < NYC; ++j) {
      const double w = i != j ? 0.0 : (i < CX ? wx[i] : wu[i - CX]);
      ASSERT_EQ(s->W[i + NYC * j], w) << i << "," << j;
    }
  for (int k = 0; k < CN; ++k)
    for (int i = 0; i < NYC; ++i)
      ASSERT_EQ(s->yref[k * NYC + i], i < CX ? xref[i] : uref[i - CX]) << k << "," << i;
  for (int i = 0; i < NYNC; ++i) ASSERT_EQ(s->yrefN[i], xref[i]) << i;
  // WN: the Riccati weight the solver computed at init; symmetric (to rounding: the
  // KKT matrix takes WN as stored) and positive definite
  double wn_max = 0.0;
  for (int i = 0; i < CX * CX; ++i) wn_max = std::max(wn_max, std::abs(s->WN[i]));
  for (int i = 0; i < CX; ++i)
    for (int j = 0; j < CX; ++j)
      ASSERT_NEAR(s->WN[i + CX * j], s->WN[j + CX * i], 1e-13 * wn_max) << i << "," << j;
  cholesky(s->WN, CX);

  // A guess near the target (xC 0.5, xL 0.8), not a trajectory of the dynamics, so the
  // defects are non-zero; xL stays within [0.7, 0.9] and the controls within a few volts,
  // and x0 is a small offset from x_0, so the step stays far from every bound.
  for (int k = 0; k <= CN; ++k) {
    const double xk[CX] = {0.45 + 0.05 * std::sin(0.31 * k), 0.02 * std::cos(0.23 * k),
                           0.8 + 0.05 * std::sin(0.19 * k + 0.4), 0.01 * std::sin(0.41 * k),
                           0.03 * std::cos(0.27 * k + 0.2), 0.05 * std::sin(0.37 * k + 1.0)};
    ASSERT_EQ(crane_nmpc_set_state_guess(s.get(), k, xk), CRANE_NMPC_SOLVED);
  }
  for (int k = 0; k < CN; ++k) {
    const double uk[CU] = {1.5 * std::sin(0.29 * k + 0.3), 0.8 * std::cos(0.43 * k)};
    ASSERT_EQ(crane_nmpc_set_control_guess(s.get(), k, uk), CRANE_NMPC_SOLVED);
  }
  ASSERT_EQ(crane_nmpc_prepare(s.get()), CRANE_NMPC_SOLVED);
  const std::vector<double> xlin(s->x, s->x + (CN + 1) * CX), ulin(s->u, s->u + CN * CV);
  double x0[CX];
  for (int i = 0; i < CX; ++i) x0[i] = xlin[i] + 0.005 * (i + 1) * (i % 2 ? -1.0 : 1.0);
  double u0[CV];
  ASSERT_EQ(crane_nmpc_feedback(s.get(), x0, u0), CRANE_NMPC_SOLVED);
  double max_u = 0.0, min_xl = 1e300, max_xl = -1e300;
  for (int k = 0; k < CN; ++k)
    for (int j = 0; j < CU; ++j) max_u = std::max(max_u, std::abs(s->u[k * CV + j]));
  for (int k = 0; k <= CN; ++k) {
    min_xl = std::min(min_xl, s->x[k * CX + 2]);
    max_xl = std::max(max_xl, s->x[k * CX + 2]);
  }
  std::printf("crane: QP active set %d entries, %d QP iterations; new plan max|u| %.3f V, xL in "
              "[%.4f, %.4f]\n",
              static_cast<int>(s->qp.nact), static_cast<int>(s->qp_iterations), max_u, min_xl,
              max_xl);
  ASSERT_EQ(s->qp.nact, 0) << "a control bound or xL row is active; move the guess";

  const KktInput<CX, CU, CV, CN, CRANE_NMPC_NZ> in{s->A,  s->B, s->xend, s->WN,   xlin.data(), ulin.data(),
                                    x0,    wx,   wu,      xref,    uref,        xref,
                                    s->Hc, s->g, s->qp.z, s->x};
  KktResult r;
  ASSERT_NO_FATAL_FAILURE(sparse_kkt_step(in, r));
  print_kkt("crane", r);
  const double rel = r.max_d / std::max(1.0, r.max_z);
  EXPECT_GT(r.max_z, 1e-2) << "trivial step";
  EXPECT_GT(r.max_dx, 1e-3) << "trivial step";
  // Forward agreement at the 1e-9 relative: the controls against max(1, max|du|),
  // the new state plan against max(1, max|dx|).
  EXPECT_LT(rel, 1e-9);
  EXPECT_LT(r.max_dxs, 1e-9 * std::max(1.0, r.max_dx));
  // Backward agreement: the reduced gradient at qp.z is 1e-9 of the one at du = 0.
  EXPECT_LT(r.g_qp / r.g_zero, 1e-9);
}

}  // namespace
