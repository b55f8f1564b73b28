// The generated MHE pend_mhe (tests/mhe_reference/pend_damp.rti: a pendulum whose
// unknown damping c is a state with zero derivative, only the angle measured) against
// an independent reference on a NONLINEAR model.
//
// prepare + feedback repeated with the SAME newest measurement and no shift is SQP
// (Gauss-Newton, full steps) on one fixed window problem (feedback stores the newest
// measurement into the window, so the repetition is consistent). Its limit must be the
// minimiser of
//   1/2 |Pa (x_0 - xbar)|^2 + 1/2 sum_k [ (th_k - y_k)^2 / s_y^2 + (w_k - w_app_k)^2 / s_w^2 ]
//   + 1/2 (th_N - y_N)^2 / s_y^2,      x_{k+1} = F(x_k, w_k)
// with F = 2 implicit-midpoint (Gauss-Legendre 1) steps per interval. Reference: Ceres
// on the single-shooting form (x_0 and the N disturbances w_k the unknowns), the
// implicit-midpoint step written here on the hand-written physics, its stage equation
// solved to full precision on Jets.
//
// Two windows: (A) the first window (arrival cost = the prior of the .rti file);
// (B) the window after 40 closed-loop samples with shifts, the arrival cost (upper
// triangular Pa, xbar after 40 QR updates) read through pend_mhe_arrival_weight/prior.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pend_mhe.h"

namespace {

constexpr int NX = PEND_MHE_NX;  // th, om, c
constexpr int NU = PEND_MHE_NU;  // w
constexpr int NY = PEND_MHE_NY;  // [th; w]
constexpr int N = PEND_MHE_N;
constexpr double T_WINDOW = 2.0;  // horizon 20 intervals over 2.0
constexpr double DT = T_WINDOW / N;
constexpr int STEPS = 2;          // integrator gl1 steps 2
constexpr double G_L = 9.81;
constexpr double SIG_Y = 0.02, SIG_W = 0.5;
constexpr double XBAR0[NX] = {0.8, 0.0, 0.2};
constexpr double SIG_PRIOR[NX] = {0.5, 1.0, 0.3};

static_assert(NX == 3 && NU == 1 && NY == 2 && PEND_MHE_NYN == 1, "pend_damp.rti changed");

template <class T>
void rhs(const T* x, const T& w, T* f) {
  using std::sin;
  f[0] = x[1];
  f[1] = -G_L * sin(x[0]) - x[2] * x[1] + w;
  f[2] = T(0.0);
}

inline double scalar_part(double v) { return v; }
template <class S, int K>
double scalar_part(const ceres::Jet<S, K>& v) { return v.a; }

// x1 = x0 + h K with K = f(x0 + h/2 K, w) (Gauss-Legendre 1 = implicit midpoint), by
// fixed-point iteration (contraction about h/2 |df/dx| ~ 0.25) until the value stops
// changing, then more sweeps so the derivative parts (same rate) settle too.
template <class T>
void midpoint_step(const T* x0, const T& w, double h, T* x1) {
  T K[NX], xs[NX], Kn[NX];
  rhs(x0, w, K);
  int settled = 0;
  for (int it = 0; it < 400 && settled < 40; ++it) {
    for (int i = 0; i < NX; ++i) xs[i] = x0[i] + (0.5 * h) * K[i];
    rhs(xs, w, Kn);
    double change = 0.0;
    for (int i = 0; i < NX; ++i) {
      change = std::max(change, std::abs(scalar_part(Kn[i] - K[i])));
      K[i] = Kn[i];
    }
    settled = change <= 1e-16 * (1 + std::abs(scalar_part(K[1]))) ? settled + 1 : 0;
  }
  for (int i = 0; i < NX; ++i) x1[i] = x0[i] + h * K[i];
}

template <class T>
void simulate(const T* x0, const T* w, T* X /* (N+1) x NX */) {
  const double h = DT / STEPS;
  for (int i = 0; i < NX; ++i) X[i] = x0[i];
  for (int k = 0; k < N; ++k) {
    T xc[NX], xn[NX];
    for (int i = 0; i < NX; ++i) xc[i] = X[k * NX + i];
    for (int s = 0; s < STEPS; ++s) {
      midpoint_step(xc, w[k], h, xn);
      for (int i = 0; i < NX; ++i) xc[i] = xn[i];
    }
    for (int i = 0; i < NX; ++i) X[(k + 1) * NX + i] = xc[i];
  }
}

struct Window {
  double Pa[NX * NX];  // column-major upper triangular square-root weight
  double xbar[NX];
  double y[N + 1];     // angle measurements of nodes 0..N
  double wapp[N];      // applied disturbances of stages 0..N-1 (their "measurement")
};

constexpr int NPAR = NX + N * NU;
constexpr int NRES = NX + N * NY + 1;

struct WindowCost {
  const Window* win;
  template <class T>
  bool operator()(const T* z, T* r) const {
    T X[(N + 1) * NX];
    simulate(z, z + NX, X);
    for (int i = 0; i < NX; ++i) {
      T acc(0.0);
      for (int j = i; j < NX; ++j) acc += win->Pa[i + NX * j] * (z[j] - win->xbar[j]);
      r[i] = acc;
    }
    for (int k = 0; k < N; ++k) {
      r[NX + k * NY] = (X[k * NX] - win->y[k]) / SIG_Y;
      r[NX + k * NY + 1] = (z[NX + k] - win->wapp[k]) / SIG_W;
    }
    r[NX + N * NY] = (X[N * NX] - win->y[N]) / SIG_Y;
    return true;
  }
};

// Plant data: RK4 with fine steps, a random piecewise-constant disturbance torque.
struct Data {
  std::vector<double> y, wtrue;
  std::vector<std::array<double, NX>> x;
};

Data make_data(int T, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Data d;
  std::array<double, NX> x = {1.0, 0.0, 0.4};
  for (int t = 0; t <= T; ++t) {
    d.x.push_back(x);
    d.y.push_back(x[0] + SIG_Y * n01(rng));
    const double w = 0.2 * n01(rng);
    d.wtrue.push_back(w);
    const int sub = 40;
    const double h = DT / sub;
    for (int s = 0; s < sub; ++s) {
      double k1[NX], k2[NX], k3[NX], k4[NX], xt[NX];
      rhs(x.data(), w, k1);
      for (int i = 0; i < NX; ++i) xt[i] = x[i] + 0.5 * h * k1[i];
      rhs(xt, w, k2);
      for (int i = 0; i < NX; ++i) xt[i] = x[i] + 0.5 * h * k2[i];
      rhs(xt, w, k3);
      for (int i = 0; i < NX; ++i) xt[i] = x[i] + h * k3[i];
      rhs(xt, w, k4);
      for (int i = 0; i < NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  return d;
}

pend_mhe_solver s;

// SQP on the current window: prepare + feedback(y_N) until the trajectory stops moving.
int iterate_to_convergence(double yN, double* change_out) {
  const double w0[NU] = {0.0};
  double est[NX], prev[(N + 1) * NX];
  int it = 0;
  double change = 1;
  for (; it < 300 && change > 1e-14; ++it) {
    std::copy(s.x, s.x + (N + 1) * NX, prev);
    EXPECT_EQ(pend_mhe_prepare(&s), PEND_MHE_SOLVED);
    EXPECT_EQ(pend_mhe_feedback(&s, &yN, w0, est), PEND_MHE_SOLVED);
    change = 0;
    for (int i = 0; i < (N + 1) * NX; ++i)
      change = std::max(change, std::abs(s.x[i] - prev[i]) / (1 + std::abs(s.x[i])));
  }
  *change_out = change;
  return it;
}

void compare_with_ceres(const Window& win, const char* label) {
  // Ceres from the prior with zero disturbances: independent of the MHE's iterates.
  double z[NPAR];
  for (int i = 0; i < NX; ++i) z[i] = win.xbar[i];
  for (int k = 0; k < N; ++k) z[NX + k] = win.wapp[k];
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<WindowCost, NRES, NPAR>(new WindowCost{&win}), nullptr, z);
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = 500;
  opt.function_tolerance = 1e-20;
  opt.gradient_tolerance = 1e-20;
  opt.parameter_tolerance = 1e-20;
  ceres::Solver::Summary sum;
  ceres::Solve(opt, &problem, &sum);
  ASSERT_TRUE(sum.IsSolutionUsable()) << sum.BriefReport();

  double X[(N + 1) * NX];
  simulate(z, z + NX, X);
  // cost of the MHE's trajectory under the reference's cost (its own x_0, w)
  double zm[NPAR], rm[NRES], rc[NRES];
  for (int i = 0; i < NX; ++i) zm[i] = s.x[i];
  for (int k = 0; k < N; ++k) zm[NX + k] = s.u[k * PEND_MHE_NV];
  WindowCost cost{&win};
  cost(zm, rm);
  cost(z, rc);
  double fm = 0, fc = 0;
  for (int i = 0; i < NRES; ++i) fm += 0.5 * rm[i] * rm[i], fc += 0.5 * rc[i] * rc[i];

  double scale[NX] = {0, 0, 0};
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < NX; ++i) scale[i] = std::max(scale[i], std::abs(X[k * NX + i]));
  double worst = 0, worst_w = 0, wscale = 1e-3;
  for (int k = 0; k < N; ++k) wscale = std::max(wscale, std::abs(z[NX + k]));
  for (int k = 0; k <= N; ++k) {
    const double* xm = pend_mhe_get_state(&s, k);
    for (int i = 0; i < NX; ++i) {
      const double rel = std::abs(xm[i] - X[k * NX + i]) / scale[i];
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-6) << label << " node " << k << " state " << i << ": MHE " << xm[i]
                           << " Ceres " << X[k * NX + i];
    }
    if (k < N) {
      const double rel = std::abs(s.u[k * PEND_MHE_NV] - z[NX + k]) / wscale;
      worst_w = std::max(worst_w, rel);
      EXPECT_LE(rel, 1e-6) << label << " disturbance " << k;
    }
  }
  std::printf("[%s] Ceres: %s\n", label, sum.BriefReport().c_str());
  std::printf("[%s] cost MHE %.12e  Ceres %.12e\n", label, fm, fc);
  std::printf("[%s] x_0 MHE   (%.10f, %.10f, %.10f)\n", label, s.x[0], s.x[1], s.x[2]);
  std::printf("[%s] x_0 Ceres (%.10f, %.10f, %.10f)\n", label, X[0], X[1], X[2]);
  std::printf("[%s] x_N MHE   (%.10f, %.10f, %.10f)\n", label, s.x[N * NX], s.x[N * NX + 1],
              s.x[N * NX + 2]);
  std::printf("[%s] x_N Ceres (%.10f, %.10f, %.10f)\n", label, X[N * NX], X[N * NX + 1],
              X[N * NX + 2]);
  std::printf("[%s] worst relative difference: states x_0..x_N %.2e (per-state scale), w %.2e\n",
              label, worst, worst_w);
}

void initial_guess(const Data& d, int first) {
  // states near the measured angles (finite-difference rates), damping at the prior
  for (int k = 0; k <= N; ++k) {
    const int t = first + k;
    const int a = std::max(t - 1, first), b = std::min(t + 1, first + N);
    double x[NX] = {d.y[t], (d.y[b] - d.y[a]) / (DT * (b - a)), XBAR0[2]};
    ASSERT_EQ(pend_mhe_set_state_guess(&s, k, x), PEND_MHE_SOLVED);
  }
}

}  // namespace

TEST(MheCeres, FirstWindowConvergesToTheCeresOptimum) {
  const Data d = make_data(N, 11);
  ASSERT_EQ(pend_mhe_init(&s), PEND_MHE_SOLVED);
  // the weights the generator emitted are the ones this test assumes
  EXPECT_DOUBLE_EQ(s.W[0], 1 / (SIG_Y * SIG_Y));
  EXPECT_DOUBLE_EQ(s.W[3], 1 / (SIG_W * SIG_W));
  EXPECT_DOUBLE_EQ(s.WN[0], 1 / (SIG_Y * SIG_Y));
  initial_guess(d, 0);
  for (int k = 0; k < N; ++k) {
    double ref[NY] = {d.y[k], 0.0};
    ASSERT_EQ(pend_mhe_set_reference(&s, k, ref), PEND_MHE_SOLVED);
  }
  double change;
  const int its = iterate_to_convergence(d.y[N], &change);
  std::printf("[first window] SQP: %d iterations, last relative change %.1e\n", its, change);
  ASSERT_LE(change, 1e-14) << "the SQP did not converge";

  Window win{};
  for (int i = 0; i < NX; ++i) {
    win.Pa[i + NX * i] = 1 / SIG_PRIOR[i];
    win.xbar[i] = XBAR0[i];
    EXPECT_DOUBLE_EQ(pend_mhe_arrival_weight(&s)[i + NX * i], win.Pa[i + NX * i]);
  }
  for (int k = 0; k <= N; ++k) win.y[k] = d.y[k];
  for (int k = 0; k < N; ++k) win.wapp[k] = 0.0;
  compare_with_ceres(win, "first window");
  std::printf("[first window] true c %.3f, estimated c at x_N %.6f\n", d.x[N][2], s.x[N * NX + 2]);
}

TEST(MheCeres, WindowAfterShiftsConvergesToTheCeresOptimumWithTheUpdatedArrivalCost) {
  const int T = N + 40;
  const Data d = make_data(T, 23);
  ASSERT_EQ(pend_mhe_init(&s), PEND_MHE_SOLVED);
  initial_guess(d, 0);
  for (int k = 0; k < N; ++k) {
    double ref[NY] = {d.y[k], 0.0};
    ASSERT_EQ(pend_mhe_set_reference(&s, k, ref), PEND_MHE_SOLVED);
  }
  const double w0[NU] = {0.0};
  double est[NX];
  for (int t = N; t < T; ++t) {  // one real-time iteration per sample
    ASSERT_EQ(pend_mhe_prepare(&s), PEND_MHE_SOLVED) << t;
    ASSERT_EQ(pend_mhe_feedback(&s, &d.y[t], w0, est), PEND_MHE_SOLVED) << t;
    ASSERT_EQ(pend_mhe_shift(&s), PEND_MHE_SOLVED) << t;
  }
  // the window now holds y_{T-N} .. y_{T-1} in its stages (the newest comes with feedback)
  for (int k = 0; k < N; ++k) {
    EXPECT_EQ(s.yref[k * NY], d.y[T - N + k]) << "stage " << k;
    EXPECT_EQ(s.yref[k * NY + 1], 0.0) << "stage " << k;
  }
  double change;
  const int its = iterate_to_convergence(d.y[T], &change);
  std::printf("[after 40 shifts] SQP: %d iterations, last relative change %.1e\n", its, change);
  ASSERT_LE(change, 1e-14) << "the SQP did not converge";
  EXPECT_EQ(s.yrefN[0], d.y[T]);

  Window win{};
  const double* Pa = pend_mhe_arrival_weight(&s);
  const double* xb = pend_mhe_arrival_prior(&s);
  for (int j = 0; j < NX; ++j) {
    win.xbar[j] = xb[j];
    for (int i = 0; i < NX; ++i) {
      win.Pa[i + NX * j] = Pa[i + NX * j];
      if (i > j) EXPECT_EQ(Pa[i + NX * j], 0.0) << "Pa is upper triangular";
    }
  }
  std::printf("[after 40 shifts] arrival: xbar (%.6f, %.6f, %.6f), diag Pa (%.3f, %.3f, %.3f)\n",
              xb[0], xb[1], xb[2], Pa[0], Pa[4], Pa[8]);
  for (int k = 0; k <= N; ++k) win.y[k] = d.y[T - N + k];
  for (int k = 0; k < N; ++k) win.wapp[k] = 0.0;
  compare_with_ceres(win, "after 40 shifts");
  std::printf("[after 40 shifts] true c %.3f, estimated c at x_N %.6f\n", d.x[T][2],
              s.x[N * NX + 2]);
}
