// The shooting integrator, generated for hand-written test models (see CMakeLists.txt):
// convergence orders, sensitivities against finite differences of the integrator and
// against the variational equations, the vehicle at the paper's interval length, the
// multiple-shooting call (threads, determinism) and the failure statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "reference.hpp"
#include "variant.hpp"

namespace {
using Vec = std::vector<double>;
constexpr int kOk = 0, kBadInput = 1, kSingular = 2, kNotFinite = 3;

double max_abs(const Vec& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}
double max_diff(const Vec& a, const Vec& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

struct Result { int status; Vec x, S; };
// One cold call (fresh workspace), with or without sensitivities.
Result run(const Variant& v, const TestPoint& t, bool sens) {
  Workspace w(v.ws_bytes);
  v.init(w.get());
  Result r;
  r.x.assign(v.nx, 0.0);
  const int nv = v.nx + v.nu + v.np;
  r.S.assign(v.nx * nv, 0.0);
  double* A = r.S.data();
  double* B = A + v.nx * v.nx;
  double* P = B + v.nx * v.nu;
  r.status = sens ? v.integrate_sens(w.get(), t.x.data(), t.u.data(), t.p.data(), r.x.data(), A, B, P)
                  : v.integrate(w.get(), t.x.data(), t.u.data(), t.p.data(), r.x.data());
  return r;
}

struct Case { const char* model; const char* method; };
std::string case_name(const testing::TestParamInfo<Case>& i) {
  return std::string(i.param.model) + "_" + i.param.method;
}
const Case kCases[] = {{"pendulum", "gl1"}, {"pendulum", "gl2"}, {"pendulum", "radau3"}, {"pendulum", "rk4"},
                       {"vehicle", "gl1"}, {"vehicle", "gl2"}, {"vehicle", "radau3"}, {"vehicle", "rk4"}};

class PerMethod : public testing::TestWithParam<Case> {};

// Global error over one interval against a fine RK4 run, for 1..64 steps; the order is
// log2(e_K / e_2K) in the asymptotic range: the finest pair whose error is still well
// above rounding, among the pairs where the scheme is stable and in its asymptotic
// regime (|log2 ratio| settled).
TEST_P(PerMethod, ConvergenceOrder) {
  const Case c = GetParam();
  const ModelFns m = model_fns(c.model);
  const TestPoint t = test_point(c.model);
  const auto vs = variants_of(c.model, c.method);
  ASSERT_GE(vs.size(), 5u);
  const Vec ref = reference_end(m, t, vs[0]->interval, 1 << 14);
  const double scale = std::max(1.0, max_abs(ref));
  std::vector<double> err;
  std::printf("%s %s (order %d): steps, relative error, observed order\n", c.model, c.method,
              vs[0]->order);
  for (const Variant* v : vs) {
    const Result r = run(*v, t, false);
    ASSERT_EQ(r.status, kOk) << v->prefix;
    err.push_back(max_diff(r.x, ref) / scale);
    const std::size_t k = err.size() - 1;
    std::printf("  %3d  %.3e  %s\n", v->steps, err[k],
                k ? std::to_string(std::log2(err[k - 1] / err[k])).c_str() : "");
  }
  double order = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 1; k < err.size(); ++k)
    if (err[k] > 2e-12 && err[k - 1] < 1e-2) order = std::log2(err[k - 1] / err[k]);
  std::printf("  measured order %.3f\n", order);
  EXPECT_NEAR(order, vs[0]->order, 0.15) << c.model << " " << c.method;
}

// Sensitivities by the implicit function theorem against central differences of the
// integrator itself (cold start each call, converged Newton: the same discrete map).
TEST_P(PerMethod, SensitivitiesMatchFiniteDifferences) {
  const Case c = GetParam();
  const std::string pre = std::string(c.model) + "_" + c.method + "_s8";  // stable for all
  const Variant* v = find_variant(pre);
  ASSERT_TRUE(v);
  const TestPoint t = test_point(c.model);
  const Result r = run(*v, t, true);
  ASSERT_EQ(r.status, kOk);
  const Result plain = run(*v, t, false);
  EXPECT_LT(max_diff(r.x, plain.x), 1e-12 * std::max(1.0, max_abs(r.x)));
  const int nx = v->nx, nv = v->nx + v->nu + v->np;
  Vec fd(nx * nv);
  for (int col = 0; col < nv; ++col) {
    TestPoint a = t, b = t;
    double* pa = col < nx ? &a.x[col] : col < nx + v->nu ? &a.u[col - nx] : &a.p[col - nx - v->nu];
    double* pb = col < nx ? &b.x[col] : col < nx + v->nu ? &b.u[col - nx] : &b.p[col - nx - v->nu];
    // central differences with steps d and d/2, Richardson-extrapolated (O(d^4))
    const double v0 = *pa, d = 1e-4 * std::max(1.0, std::fabs(v0));
    Vec D[2];
    for (int k = 0; k < 2; ++k) {
      const double dk = k ? d / 2 : d;
      *pa = v0 + dk;
      *pb = v0 - dk;
      const Result ra = run(*v, a, false), rb = run(*v, b, false);
      ASSERT_EQ(ra.status, kOk);
      ASSERT_EQ(rb.status, kOk);
      D[k].resize(nx);
      for (int i = 0; i < nx; ++i) D[k][i] = (ra.x[i] - rb.x[i]) / (2 * dk);
    }
    for (int i = 0; i < nx; ++i) fd[i + nx * col] = (4 * D[1][i] - D[0][i]) / 3;
  }
  // relative to the largest entry of each column (columns have different units)
  double worst = 0;
  for (int col = 0; col < nv; ++col) {
    double cm = 0, dm = 0;
    for (int i = 0; i < nx; ++i) {
      cm = std::max(cm, std::fabs(r.S[i + nx * col]));
      dm = std::max(dm, std::fabs(r.S[i + nx * col] - fd[i + nx * col]));
    }
    if (cm > 0) worst = std::max(worst, dm / cm);
    else EXPECT_LT(dm, 1e-9) << "column " << col;
  }
  std::printf("%s: max column-relative |S - FD| = %.2e\n", pre.c_str(), worst);
  EXPECT_LT(worst, 1e-6);
}

// Sensitivities against the variational equations integrated tightly: the difference
// is the method's discretisation error and falls at the method's order.
TEST_P(PerMethod, SensitivitiesMatchVariationalEquations) {
  const Case c = GetParam();
  const ModelFns m = model_fns(c.model);
  const TestPoint t = test_point(c.model);
  const auto vs = variants_of(c.model, c.method);
  Vec xr, Sr;
  reference_sens(m, t, vs[0]->interval, 1 << 12, xr, Sr);
  const double scale = max_abs(Sr);
  std::printf("%s %s: steps, max |S - S_ref| / max |S_ref|\n", c.model, c.method);
  Vec err;
  for (const Variant* v : vs) {
    if (v->steps < 4) continue;
    const Result r = run(*v, t, true);
    ASSERT_EQ(r.status, kOk);
    err.push_back(max_diff(r.S, Sr) / scale);
    std::printf("  %3d  %.3e\n", v->steps, err.back());
  }
  EXPECT_LT(err.back(), vs[0]->order >= 4 ? 5e-8 : 2e-4);
  // falls at the order while above rounding
  const std::size_t k = err.size() - 2;
  if (err[k + 1] > 1e-11) EXPECT_NEAR(std::log2(err[k] / err[k + 1]), vs[0]->order, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Integrator, PerMethod, testing::ValuesIn(kCases), case_name);

// The vehicle at the paper's interval (1 m at 10 m/s) with each method's chosen steps:
// one interval and 20 chained intervals (a 20 m horizon, constant controls) against a
// fine RK4; stable (finite, bounded) and within the stated error.
TEST(Vehicle, PaperIntervalErrorPerMethod) {
  const ModelFns m = model_fns("vehicle");
  const TestPoint t = test_point("vehicle");
  const Vec ref1 = reference_end(m, t, 1.0, 1 << 13);
  Vec ref20 = t.x;
  {
    TestPoint tt = t;
    for (int k = 0; k < 20; ++k) { tt.x = ref20; ref20 = reference_end(m, tt, 1.0, 1 << 12); }
  }
  // "paper": the paper's order-2 method with the 2 steps the vehicle NMPC and MHE use.
  struct Bound { const char* method; double one, twenty; };
  const Bound bounds[] = {{"paper", 1e-2, 1e-3}, {"gl1", 1e-2, 5e-2}, {"gl2", 1e-3, 1e-2},
                          {"radau3", 1e-3, 1e-2}, {"rk4", 1e-3, 1e-2}};
  std::printf("vehicle, 1 m intervals: method steps newton | err 1 interval | err 20 m (state max-norm, relative to max|x|)\n");
  for (const Bound& b : bounds) {
    const Variant* v = find_variant(std::string("vehms_") + b.method);
    ASSERT_TRUE(v);
    Workspace w(v->ws_bytes);
    v->init(w.get());
    Vec x = t.x, xn(v->nx);
    ASSERT_EQ(v->integrate(w.get(), x.data(), t.u.data(), t.p.data(), xn.data()), kOk);
    const double e1 = max_diff(xn, ref1) / max_abs(ref1);
    for (int k = 0; k < 20; ++k) {
      ASSERT_EQ(v->integrate(w.get(), x.data(), t.u.data(), t.p.data(), xn.data()), kOk) << k;
      x = xn;
    }
    const double e20 = max_diff(x, ref20) / max_abs(ref20);
    std::printf("  %-6s %2d %d | %.3e | %.3e\n", b.method, v->steps, v->newton, e1, e20);
    EXPECT_LT(e1, b.one) << b.method;
    EXPECT_LT(e20, b.twenty) << b.method;
  }
}

// Inputs of a multiple-shooting call over v's intervals: the test point, varied along
// the horizon so that no two intervals are alike.
void horizon_inputs(const TestPoint& t, const Variant& v, Vec& X, Vec& U, Vec& P) {
  const int N = v.intervals, nx = v.nx, nu = v.nu, np = v.np;
  X.assign(N * nx, 0);
  U.assign(N * nu, 0);
  P.assign(N * np, 0);
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nx; ++i) X[k * nx + i] = t.x[i] * (1 + 0.01 * k) + 0.001 * k;
    for (int i = 0; i < nu; ++i) U[k * nu + i] = t.u[i] * (1 - 0.02 * k);
    for (int i = 0; i < np; ++i) P[k * np + i] = t.p[i];
  }
}

// The multiple-shooting call: each interval equals the single-interval call, the
// result with 2 threads equals the one with 1 thread bit for bit, warm starts work.
void check_multiple_shooting(const char* prefix, const std::string& model) {
  const Variant* v = find_variant(prefix);
  ASSERT_TRUE(v);
  const TestPoint t = test_point(model);
  const int N = v->intervals, nx = v->nx, nu = v->nu, np = v->np;
  Vec X, U, P;
  horizon_inputs(t, *v, X, U, P);
  auto run_ms = [&](int threads, int calls, Vec& xn, Vec& A, Vec& B, Vec& Pd) {
    Workspace w(v->ms_bytes);
    v->ms_init(w.get());
    EXPECT_EQ(v->ms_set_threads(w.get(), threads), kOk);
    xn.assign(N * nx, 0); A.assign(N * nx * nx, 0); B.assign(N * nx * nu, 0); Pd.assign(N * nx * np, 0);
    for (int c = 0; c < calls; ++c)
      EXPECT_EQ(v->integrate_ms(w.get(), X.data(), U.data(), P.data(), xn.data(), A.data(), B.data(), Pd.data()), kOk);
  };
  Vec x1, A1, B1, P1, x2, A2, B2, P2;
  for (int calls : {1, 3}) {
    run_ms(1, calls, x1, A1, B1, P1);
    run_ms(2, calls, x2, A2, B2, P2);
    EXPECT_EQ(0, std::memcmp(x1.data(), x2.data(), x1.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(A1.data(), A2.data(), A1.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(B1.data(), B2.data(), B1.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(P1.data(), P2.data(), P1.size() * sizeof(double)));
  }
  // warm-started (3rd call) vs the converged solution (a variant with the same steps
  // and 8 Newton iterations, cold), when there is one
  Vec xc, Ac, Bc, Pc;
  run_ms(1, 1, xc, Ac, Bc, Pc);
  const Variant* conv = find_variant(model + "_" + v->method + "_s" + std::to_string(v->steps));
  if (conv && conv->interval == v->interval) {
    double ex = 0, eA = 0;
    for (int k = 0; k < N; ++k) {
      TestPoint tk{Vec(X.begin() + k * nx, X.begin() + (k + 1) * nx),
                   Vec(U.begin() + k * nu, U.begin() + (k + 1) * nu),
                   Vec(P.begin() + k * np, P.begin() + (k + 1) * np)};
      const Result r = run(*conv, tk, true);
      ASSERT_EQ(r.status, kOk);
      ex = std::max(ex, max_diff(r.x, Vec(x1.begin() + k * nx, x1.begin() + (k + 1) * nx)));
      eA = std::max(eA, max_diff(Vec(r.S.begin(), r.S.begin() + nx * nx),
                                 Vec(A1.begin() + k * nx * nx, A1.begin() + (k + 1) * nx * nx)));
    }
    std::printf("%s: 3rd (warm) call vs converged Newton: |dx| %.2e, |dA| %.2e\n", prefix, ex, eA);
    // Newton error (2 iterations a step, warm) far below the discretisation error
    EXPECT_LT(ex, 1e-7 * max_abs(x1));
    EXPECT_LT(eA, 1e-6 * max_abs(A1));
  }
  // interval k of the cold multiple-shooting call = a cold single-interval call
  for (int k = 0; k < N; k += 7) {
    TestPoint tk{Vec(X.begin() + k * nx, X.begin() + (k + 1) * nx),
                 Vec(U.begin() + k * nu, U.begin() + (k + 1) * nu),
                 Vec(P.begin() + k * np, P.begin() + (k + 1) * np)};
    const Result r = run(*v, tk, true);
    ASSERT_EQ(r.status, kOk);
    EXPECT_EQ(0, std::memcmp(r.x.data(), xc.data() + k * nx, nx * sizeof(double))) << k;
    EXPECT_EQ(0, std::memcmp(r.S.data(), Ac.data() + k * nx * nx, nx * nx * sizeof(double))) << k;
  }
}
TEST(MultipleShooting, PendulumThreadsBitwiseIdentical) { check_multiple_shooting("pendms_gl2", "pendulum"); }
TEST(MultipleShooting, VehicleThreadsBitwiseIdentical) {
  for (const char* p : {"vehms_gl1", "vehms_gl2", "vehms_radau3", "vehms_rk4"}) {
    SCOPED_TRACE(p);
    check_multiple_shooting(p, "vehicle");
  }
}

// The vehicle's time t is a quadrature state (no f depends on it): vehms_gl2 leaves it
// out of the Newton system, vehms_gl2_full keeps the whole system. Their Newton steps are
// the same mathematically (the full system's quadrature rows are solved explicitly), so
// states and sensitivities agree to rounding, over several warm calls and a shift.
TEST(Quadrature, ReducedNewtonSystemEqualsTheFullOne) {
  const Variant* red = find_variant("vehms_gl2");
  const Variant* full = find_variant("vehms_gl2_full");
  ASSERT_TRUE(red && full);
  ASSERT_LT(red->ms_bytes, full->ms_bytes);  // the smaller Newton matrix
  const TestPoint t = test_point("vehicle");
  const int N = red->intervals, nx = red->nx, nu = red->nu, np = red->np;
  Vec X, U, P;
  horizon_inputs(t, *red, X, U, P);
  Workspace wr(red->ms_bytes), wf(full->ms_bytes);
  red->ms_init(wr.get());
  full->ms_init(wf.get());
  for (int call = 0; call < 4; ++call) {
    Vec xr(N * nx), Ar(N * nx * nx), Br(N * nx * nu), Pr(N * nx * np);
    Vec xf = xr, Af = Ar, Bf = Br, Pf = Pr;
    ASSERT_EQ(red->integrate_ms(wr.get(), X.data(), U.data(), P.data(), xr.data(), Ar.data(), Br.data(), Pr.data()), kOk);
    ASSERT_EQ(full->integrate_ms(wf.get(), X.data(), U.data(), P.data(), xf.data(), Af.data(), Bf.data(), Pf.data()), kOk);
    EXPECT_LT(max_diff(xr, xf), 1e-12 * max_abs(xf)) << call;
    EXPECT_LT(max_diff(Ar, Af), 1e-11 * max_abs(Af)) << call;
    EXPECT_LT(max_diff(Br, Bf), 1e-11 * max_abs(Bf)) << call;
    EXPECT_LT(max_diff(Pr, Pf), 1e-11 * max_abs(Pf)) << call;
    for (int k = 0; k < N; ++k) X[k * nx + 2] += 0.01;  // the next call is warm, not converged
    if (call == 1) {
      red->ms_shift(wr.get());
      full->ms_shift(wf.get());
    }
  }
}

// Failures give a status and leave the outputs untouched; the next good call works.
TEST(Status, SingularNanAndBadInput) {
  for (const char* pre : {"scal_gl1", "scal_rk4"}) {
    SCOPED_TRACE(pre);
    const Variant* v = find_variant(pre);
    ASSERT_TRUE(v);
    Workspace w(v->ws_bytes);
    v->init(w.get());
    const double x[1] = {1.0};
    double xn[1] = {-7.0}, A[1] = {-7.0}, P[2] = {-7.0, -7.0};
    const bool implicit = std::string(v->method) != "rk4";
    // x' = 16 x: 1 - h/2 * 16 = 0 for h = 0.125 (implicit midpoint's Newton matrix)
    const double sing[2] = {16.0, 1.0};
    EXPECT_EQ(v->integrate_sens(w.get(), x, nullptr, sing, xn, A, nullptr, P),
              implicit ? kSingular : kOk);
    if (implicit) { EXPECT_EQ(xn[0], -7.0); EXPECT_EQ(A[0], -7.0); EXPECT_EQ(P[0], -7.0); }
    xn[0] = A[0] = P[0] = -7.0;
    const double nan_model[2] = {-0.5, -1.0};  // sqrt(-1) inside the model
    EXPECT_EQ(v->integrate_sens(w.get(), x, nullptr, nan_model, xn, A, nullptr, P), kNotFinite);
    EXPECT_EQ(xn[0], -7.0);
    EXPECT_EQ(A[0], -7.0);
    const double nan_jac[2] = {std::nan(""), 0.25};  // is an input NaN: bad input
    EXPECT_EQ(v->integrate(w.get(), x, nullptr, nan_jac, xn), kBadInput);
    const double nan_in[1] = {std::nan("")}, good[2] = {-0.5, 0.25};
    EXPECT_EQ(v->integrate(w.get(), nan_in, nullptr, good, xn), kBadInput);
    const double inf_p[2] = {-0.5, HUGE_VAL};
    EXPECT_EQ(v->integrate(w.get(), x, nullptr, inf_p, xn), kBadInput);
    EXPECT_EQ(v->integrate(w.get(), x, nullptr, nullptr, xn), kBadInput);
    EXPECT_EQ(xn[0], -7.0);
    // recovers: exact solution of x' = -x/2 + 1/2 from 1 stays 1
    EXPECT_EQ(v->integrate_sens(w.get(), x, nullptr, good, xn, A, nullptr, P), kOk);
    EXPECT_NEAR(xn[0], 1.0, 1e-14);
    EXPECT_NEAR(A[0], std::exp(-0.0625), 1e-4);
  }
}

// Two stages solve the Newton system by block elimination, which needs the first
// stage's block E = a11 I - h J (a = (hA)^-1, a11 = 3/h for Gauss-Legendre) regular.
// x' = 24 x + 1 with h = 0.125 makes E exactly singular while the Newton matrix
// I - 3 A is not (det 1/4): the step must fall back to M itself and give the exact
// GL2 step, x1 + 1/24 = R(3) (x0 + 1/24) with R(z) = (1 + z/2 + z^2/12) /
// (1 - z/2 + z^2/12) = 13.
TEST(Status, TwoStageBlockEliminationFallsBackWhenItsBlockIsSingular) {
  const Variant* v = find_variant("scal_gl2");
  ASSERT_TRUE(v);
  Workspace w(v->ws_bytes);
  v->init(w.get());
  const double x[1] = {1.0}, p[2] = {24.0, 1.0};
  double xn[1] = {0.0}, A[1] = {0.0}, P[2] = {0.0, 0.0};
  for (int call = 0; call < 2; ++call) {  // cold, then warm (reusing the factorisation)
    ASSERT_EQ(v->integrate_sens(w.get(), x, nullptr, p, xn, A, nullptr, P), kOk) << call;
    EXPECT_NEAR(xn[0], 13.5, 1e-12) << call;
    EXPECT_NEAR(A[0], 13.0, 1e-12) << call;
  }
  // and a regular block: x' = -x/2 + 1, z = -1/16 (cold: a warm call would start
  // Newton with the factorisation at the other p)
  v->init(w.get());
  const double z = -0.0625, R = (1 + z / 2 + z * z / 12) / (1 - z / 2 + z * z / 12);
  const double q[2] = {-0.5, 1.0};
  ASSERT_EQ(v->integrate_sens(w.get(), x, nullptr, q, xn, A, nullptr, P), kOk);
  EXPECT_NEAR(xn[0], 2.0 + R * (1.0 - 2.0), 1e-14);
  EXPECT_NEAR(A[0], R, 1e-14);
}

// Warm start: with the previous call's stages, Newton starts converged.
TEST(WarmStart, SecondCallStartsFromPreviousStages) {
  const Variant* v = find_variant("pendulum_gl2_s4");
  ASSERT_TRUE(v);
  const TestPoint t = test_point("pendulum");
  Workspace w(v->ws_bytes);
  v->init(w.get());
  Vec xn(v->nx);
  ASSERT_EQ(v->integrate(w.get(), t.x.data(), t.u.data(), t.p.data(), xn.data()), kOk);
  ASSERT_EQ(v->integrate(w.get(), t.x.data(), t.u.data(), t.p.data(), xn.data()), kOk);
  EXPECT_LT(v->newton_step(w.get()), 1e-14);
}

}  // namespace

// Shifting the warm starts with the trajectory (as RTI does): interval k, now started
// from the old x_{k+1}, u_{k+1}, starts its Newton iterations at that interval's
// solution.
TEST(WarmStart, ShiftFollowsTheTrajectory) {
  const Variant* v = find_variant("vehms_gl2");
  ASSERT_TRUE(v);
  const TestPoint t = test_point("vehicle");
  const int N = v->intervals, nx = v->nx, nu = v->nu, np = v->np;
  Vec X(N * nx), U(N * nu), P(N * np), Xn(N * nx), A(N * nx * nx), B(N * nx * nu), Pd(N * nx * np);
  for (int k = 0; k < N; ++k) {  // a different operating point on every interval
    for (int i = 0; i < nx; ++i) X[k * nx + i] = t.x[i] * (i >= 2 && i <= 12 ? 1 + 0.03 * k : 1.0);
    for (int i = 0; i < nu; ++i) U[k * nu + i] = t.u[i] * (1 + 0.05 * k);
    for (int i = 0; i < np; ++i) P[k * np + i] = t.p[i];
  }
  Workspace w(v->ms_bytes);
  v->ms_init(w.get());
  for (int it = 0; it < 4; ++it)  // the same inputs: warm starts converge
    ASSERT_EQ(v->integrate_ms(w.get(), X.data(), U.data(), P.data(), Xn.data(), A.data(), B.data(), Pd.data()), kOk);
  Vec X2(X), U2(U);
  for (int k = 0; k + 1 < N; ++k) {
    for (int i = 0; i < nx; ++i) X2[k * nx + i] = X[(k + 1) * nx + i];
    for (int i = 0; i < nu; ++i) U2[k * nu + i] = U[(k + 1) * nu + i];
  }
  Workspace ws(v->ms_bytes);  // the same state, then shifted
  std::memcpy(ws.get(), w.get(), v->ms_bytes);
  v->ms_shift(ws.get());
  ASSERT_EQ(v->integrate_ms(ws.get(), X2.data(), U2.data(), P.data(), Xn.data(), A.data(), B.data(), Pd.data()), kOk);
  ASSERT_EQ(v->integrate_ms(w.get(), X2.data(), U2.data(), P.data(), Xn.data(), A.data(), B.data(), Pd.data()), kOk);
  double shifted = 0, unshifted = 0;
  for (int k = 0; k + 1 < N; ++k) {
    shifted = std::max(shifted, v->ms_newton_step(ws.get(), k));
    unshifted = std::max(unshifted, v->ms_newton_step(w.get(), k));
  }
  std::printf("last Newton update after a shift: %.2e shifted, %.2e without shifting the warm start\n",
              shifted, unshifted);
  EXPECT_LT(shifted, 0.1 * unshifted);
}
