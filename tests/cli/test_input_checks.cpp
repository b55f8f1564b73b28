// The setters' input checks of two generated NMPC solvers (the pendulum swing-up and the
// paper's vehicle): full weights checked symmetric positive semidefinite by a shifted
// Cholesky, W = 0 and W = -W refused, the vehicle's friction outside its declared range
// refused, x0 outside its plausibility refused; every refusal leaves the struct byte for
// byte as it was, and an accepted value is stored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "pendulum_swingup.h"
#include "vehicle_nmpc.h"

namespace {

// One solver's calls, so that both run the same checks.
template <class S>
struct Api {
  int ny, nyn, nx, N;
  int (*init)(S*);
  int (*set_weight)(S*, int, const double*);
  const double* (*W)(const S*, int terminal);
};

pendulum_swingup_solver ps, ps_copy;
vehicle_nmpc_solver vs, vs_copy;

const double* pendulum_W(const pendulum_swingup_solver* s, int t) { return t ? s->WN : s->W; }
const double* vehicle_W(const vehicle_nmpc_solver* s, int t) { return t ? s->WN : s->W; }

// The file's weight as the solver holds it after init plus t (e0 + e1)(e0 + e1)': a
// semidefinite term that couples entries 0 and 1, so a valid full weight.
std::vector<double> coupled(const double* W, int n) {
  std::vector<double> v(W, W + n * n);
  const double t = std::max(v[0], 1.0);
  for (int i : {0, 1})
    for (int j : {0, 1}) v[i + n * j] += t;
  return v;
}

template <class S>
void check_weights(S& s, S& copy, const Api<S>& a) {
  ASSERT_EQ(a.init(&s), 0);
  for (int terminal = 0; terminal < 2; ++terminal) {
    const int n = terminal ? a.nyn : a.ny, stage = terminal ? a.N : -1;  // -1: every stage
    std::vector<double> good = coupled(a.W(&s, terminal), n);
    ASSERT_EQ(a.set_weight(&s, stage, good.data()), 0) << "a definite full weight";
    for (int i = 0; i < n; ++i)  // stored as (W + W')/2 (a Riccati weight is symmetric to
      for (int j = 0; j < n; ++j)  // rounding only)
        EXPECT_EQ(a.W(&s, terminal)[i + n * j], (good[i + n * j] + good[j + n * i]) / 2);
    std::memcpy(&copy, &s, sizeof s);
    auto refused = [&](const std::vector<double>& W, const char* what) {
      EXPECT_EQ(a.set_weight(&s, stage, W.data()), 5) << what << " terminal " << terminal;
      EXPECT_EQ(std::memcmp(&copy, &s, sizeof s), 0) << what << ": something changed";
    };
    std::vector<double> neg = good;  // W = -W
    for (double& w : neg) w = -w;
    refused(neg, "W = -W");
    std::vector<double> asym = good;  // the coupling on one side only
    asym[1] = 0;
    refused(asym, "a non-symmetric W");
    std::vector<double> indef = good;  // positive diagonal, coupling 2 sqrt(w00 w11): indefinite
    indef[1] = indef[n] = 2 * std::sqrt(good[0] * good[1 + n]);
    refused(indef, "an indefinite W with a positive diagonal");
    // rank one plus a small negative shift: diagonal positive, n - 1 eigenvalues -1e-6
    std::vector<double> v(n), shifted(n * n);
    for (int i = 0; i < n; ++i) v[i] = 1 + 0.1 * i;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) shifted[i + n * j] = v[i] * v[j] - (i == j ? 1e-6 : 0);
    refused(shifted, "slightly indefinite");
    std::vector<double> zero(n * n, 0.0);
    if (!terminal) refused(zero, "W = 0 (stage)");
    // semidefinite is enough: the rank-one v v' passes (rounding within the tolerance)
    std::vector<double> rank1(n * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) rank1[i + n * j] = v[i] * v[j];
    EXPECT_EQ(a.set_weight(&s, stage, rank1.data()), 0) << "rank one, terminal " << terminal;
    if (terminal) EXPECT_EQ(a.set_weight(&s, stage, zero.data()), 0) << "a zero terminal weight";
    // an asymmetry within the tolerance is accepted and stored symmetrised
    std::vector<double> near = good;
    near[1] *= 1 + 1e-15;
    ASSERT_EQ(a.set_weight(&s, stage, near.data()), 0);
    EXPECT_EQ(a.W(&s, terminal)[1], a.W(&s, terminal)[n]);
  }
}

}  // namespace

TEST(InputChecks, PendulumWeights) {
  check_weights(ps, ps_copy,
                Api<pendulum_swingup_solver>{PENDULUM_SWINGUP_NY, PENDULUM_SWINGUP_NYN,
                                             PENDULUM_SWINGUP_NX, PENDULUM_SWINGUP_N,
                                             pendulum_swingup_init,
                                             pendulum_swingup_set_weight, pendulum_W});
}

TEST(InputChecks, VehicleWeights) {
  check_weights(vs, vs_copy,
                Api<vehicle_nmpc_solver>{VEHICLE_NMPC_NY, VEHICLE_NMPC_NYN, VEHICLE_NMPC_NX, VEHICLE_NMPC_N,
                                         vehicle_nmpc_init, vehicle_nmpc_set_weight, vehicle_W});
}

TEST(InputChecks, VehicleFrictionOutsideItsRangeIsRefused) {
  ASSERT_EQ(vehicle_nmpc_init(&vs), 0);
  EXPECT_DOUBLE_EQ(vs.p[1], 0.05);  // init: 0 is outside [0.05, 1.5], its nearest end
  double p[2] = {0.01, 0.3};
  ASSERT_EQ(vehicle_nmpc_set_params(&vs, -1, p), 0);
  for (int k = 0; k <= VEHICLE_NMPC_N; ++k) EXPECT_DOUBLE_EQ(vs.p[2 * k + 1], 0.3);
  std::memcpy(&vs_copy, &vs, sizeof vs);
  for (double mu : {0.0, -1.0, 1e6, 0.0499, 1.5001}) {
    p[1] = mu;
    EXPECT_EQ(vehicle_nmpc_set_params(&vs, -1, p), VEHICLE_NMPC_BAD_ARGUMENT) << mu;
    EXPECT_EQ(vehicle_nmpc_set_params(&vs, 4, p), VEHICLE_NMPC_BAD_ARGUMENT) << mu;
    EXPECT_EQ(std::memcmp(&vs_copy, &vs, sizeof vs), 0) << "mu " << mu << " changed something";
  }
  for (double mu : {0.05, 1.5}) {  // the ends belong to the range
    p[1] = mu;
    EXPECT_EQ(vehicle_nmpc_set_params(&vs, 2, p), 0) << mu;
    EXPECT_DOUBLE_EQ(vs.p[2 * 2 + 1], mu);
  }
  p[0] = 1e3;  // the curvature has no declared range: any finite value
  p[1] = 0.3;
  EXPECT_EQ(vehicle_nmpc_set_params(&vs, -1, p), 0);
}

TEST(InputChecks, VehicleSteeringBeyondItsPlausibilityIsRefusedBeforeThePlan) {
  ASSERT_EQ(vehicle_nmpc_init(&vs), 0);
  std::vector<double> x0(VEHICLE_NMPC_NX, 0.0), u(VEHICLE_NMPC_NU);
  x0[2] = 10;                                         // vx
  for (int i = 9; i < 13; ++i) x0[i] = 10 / 0.344;    // the wheels roll (Re = 0.344)
  ASSERT_EQ(vehicle_nmpc_set_state_guess(&vs, -1, x0.data()), 0);
  ASSERT_EQ(vehicle_nmpc_prepare(&vs), 0);
  std::memcpy(&vs_copy, &vs, sizeof vs);
  // delta's hard bound [-0.6, 0.6] widened by 10 times its width 1.2: [-12.6, 12.6]
  x0[13] = 12.7;
  EXPECT_EQ(vehicle_nmpc_feedback(&vs, x0.data(), u.data()), VEHICLE_NMPC_IMPLAUSIBLE_INPUT);
  // the plan and the preparation are untouched (only the fallback's count moved)
  EXPECT_EQ(std::memcmp(vs_copy.x, vs.x, sizeof vs.x), 0);
  EXPECT_EQ(std::memcmp(vs_copy.u, vs.u, sizeof vs.u), 0);
  EXPECT_EQ(vs.prepared, 1);
  x0[13] = 0.1;
  EXPECT_NE(vehicle_nmpc_feedback(&vs, x0.data(), u.data()), VEHICLE_NMPC_IMPLAUSIBLE_INPUT);
}
