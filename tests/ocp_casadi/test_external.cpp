// An external C function (external.rti, pend_accel.c): the user's Jacobian against
// central differences of the user's function; the generated model functions that call
// it against central differences and against the same model written in the language;
// the OCP on it against the OCP without it, converged and in a closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

extern "C" {
#include "ext_nmpc.h"
#include "pend_ext_model.h"
#include "pend_sym_model.h"
#include "sym_nmpc.h"
void pend_ext_accel(const double* in, double* out);
void pend_ext_accel_jac(const double* in, double* jac);
}

namespace {

const std::vector<std::vector<double>> kPoints = {
    {0.0, 0.35, 0.0, 0.0, 1.0}, {0.3, -1.2, 0.7, 2.5, -6.0}, {-1.0, 2.9, -3.0, -4.0, 8.0}};

double rel(double a, double b) { return std::fabs(a - b) / std::fmax(1.0, std::fabs(b)); }

TEST(OcpExternal, UserJacobianMatchesCentralDifferences) {
  for (const auto& pt : kPoints) {
    const double in[3] = {pt[1], pt[3], pt[4]};
    double jac[6], hi[2], lo[2];
    pend_ext_accel_jac(in, jac);
    for (int j = 0; j < 3; ++j) {
      double a[3] = {in[0], in[1], in[2]}, b[3] = {in[0], in[1], in[2]};
      const double h = 1e-6 * std::fmax(1.0, std::fabs(in[j]));
      a[j] += h;
      b[j] -= h;
      pend_ext_accel(a, hi);
      pend_ext_accel(b, lo);
      for (int i = 0; i < 2; ++i)
        EXPECT_LT(rel(jac[i + 2 * j], (hi[i] - lo[i]) / (2 * h)), 1e-7) << "entry " << i << "," << j;
    }
  }
}

TEST(OcpExternal, ModelFunctionsMatchTheModelWithoutIt) {
  for (const auto& pt : kPoints) {
    const double* x = pt.data();
    const double* u = pt.data() + 4;
    // the Jacobians' structural zeros are not written
    double fe[4], fs[4], je[16] = {0}, js[16] = {0}, jue[4] = {0}, jus[4] = {0}, p = 0, dp[1];
    pend_ext_f_jac(x, u, &p, fe, je, jue, dp);
    pend_sym_f_jac(x, u, &p, fs, js, jus, dp);
    for (int i = 0; i < 4; ++i) EXPECT_LT(rel(fe[i], fs[i]), 1e-14) << i;
    for (int i = 0; i < 16; ++i) EXPECT_LT(rel(je[i], js[i]), 1e-13) << "dfdx " << i;
    for (int i = 0; i < 4; ++i) EXPECT_LT(rel(jue[i], jus[i]), 1e-13) << "dfdu " << i;
    // and the generated Jacobian against central differences of the generated f
    for (int j = 0; j < 4; ++j) {
      double a[4], b[4], ha[4], hb[4];
      for (int i = 0; i < 4; ++i) a[i] = b[i] = x[i];
      const double h = 1e-6 * std::fmax(1.0, std::fabs(x[j]));
      a[j] += h;
      b[j] -= h;
      pend_ext_f(a, u, &p, ha);
      pend_ext_f(b, u, &p, hb);
      for (int i = 0; i < 4; ++i) EXPECT_LT(rel(je[i + 4 * j], (ha[i] - hb[i]) / (2 * h)), 1e-7);
    }
  }
}

template <class S>
struct Loop {
  int (*init)(S*);
  int (*prepare)(S*);
  int (*feedback)(S*, const double*, double*);
  int (*shift)(S*);
  int (*guess)(S*, int, const double*);
};

// Converged RTI at x0, then a closed loop of 40 samples on the plan's own prediction:
// every control of both.
template <class S>
std::vector<double> run(S* s, const Loop<S>& a) {
  std::vector<double> out, x = {0.0, 0.35, 0.0, 0.0};
  double u0 = 0;
  a.init(s);
  EXPECT_EQ(a.guess(s, -1, x.data()), 0);
  for (int it = 0; it < 30; ++it) {
    EXPECT_EQ(a.prepare(s), 0);
    EXPECT_EQ(a.feedback(s, x.data(), &u0), 0);
  }
  for (int k = 0; k < 20; ++k) out.push_back(s->u[k]);
  for (int t = 0; t < 40; ++t) {
    EXPECT_EQ(a.prepare(s), 0);
    EXPECT_EQ(a.feedback(s, x.data(), &u0), 0);
    out.push_back(u0);
    a.shift(s);
    x.assign(s->x, s->x + 4);
  }
  return out;
}

TEST(OcpExternal, SolvesAsTheOcpWithoutIt) {
  static ext_nmpc_solver e;
  static sym_nmpc_solver y;
  const std::vector<double> ue = run(&e, Loop<ext_nmpc_solver>{ext_nmpc_init, ext_nmpc_prepare, ext_nmpc_feedback,
                                                               ext_nmpc_shift, ext_nmpc_set_state_guess});
  const std::vector<double> us = run(&y, Loop<sym_nmpc_solver>{sym_nmpc_init, sym_nmpc_prepare, sym_nmpc_feedback,
                                                               sym_nmpc_shift, sym_nmpc_set_state_guess});
  ASSERT_EQ(ue.size(), us.size());
  double worst = 0, umax = 0;
  for (size_t k = 0; k < ue.size(); ++k) {
    worst = std::fmax(worst, std::fabs(ue[k] - us[k]));
    umax = std::fmax(umax, std::fabs(us[k]));
  }
  std::printf("max |u_external - u_language| = %.3g over %zu controls (largest |u| %.3g)\n", worst,
              ue.size(), umax);
  EXPECT_LT(worst, 1e-9 * umax) << "controls of the OCP with the external against without";
  EXPECT_NEAR(umax, 8.0, 1e-9) << "the force bound is reached";
}

}  // namespace
