// The per-stage data's run-time calls on the solvers of perstage.rti: k = -1 for every
// stage in set_reference and set_weight, one weight per stage or one for all, bounds
// given by parameters evaluated per stage (and refused when they cross), and the
// `shift references params` option over a closed loop of many samples.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

extern "C" {
#include "ps_shift.h"
#include "ps_weights.h"
}

namespace {

constexpr int N = PS_WEIGHTS_N, NY = PS_WEIGHTS_NY, NYN = PS_WEIGHTS_NYN, NV = PS_WEIGHTS_NV;
const std::vector<double> kX0 = {0.0, 0.35, 0.0, 0.0};

std::vector<double> diag(const std::vector<double>& d) {
  std::vector<double> W(d.size() * d.size(), 0.0);
  for (size_t i = 0; i < d.size(); ++i) W[i + d.size() * i] = d[i];
  return W;
}

// A solver after init with every node's (umax, pmax) = (10, 1): init's parameters
// (each range's end nearest 0) leave the cart no room, -0 <= p <= 0.
template <class S>
std::unique_ptr<S> fresh(int (*init)(S*), int (*set_params)(S*, int, const double*)) {
  auto s = std::make_unique<S>();
  init(s.get());
  const double p[2] = {10.0, 1.0};
  EXPECT_EQ(set_params(s.get(), -1, p), 0);
  return s;
}

// A few real-time iterations at kX0: the plan they leave.
std::vector<double> iterate(ps_weights_solver* s, int n = 4) {
  std::vector<double> u0(1);
  EXPECT_EQ(ps_weights_set_state_guess(s, -1, kX0.data()), 0);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(ps_weights_prepare(s), 0);
    EXPECT_EQ(ps_weights_feedback(s, kX0.data(), u0.data()), 0);
  }
  return std::vector<double>(s->u, s->u + N * NV);
}

TEST(OcpPerstage, ReferenceForEveryStage) {
  const std::vector<double> y = {0.05, -0.01, 0.0, 0.2, 0.0};
  auto a = fresh(ps_weights_init, ps_weights_set_params), b = fresh(ps_weights_init, ps_weights_set_params);
  EXPECT_EQ(ps_weights_set_reference(a.get(), -1, y.data()), 0);
  for (int k = 0; k < N; ++k) EXPECT_EQ(ps_weights_set_reference(b.get(), k, y.data()), 0);
  for (int k = 0; k < N * NY; ++k) EXPECT_EQ(a->yref[k], y[k % NY]) << k;
  EXPECT_EQ(a->yrefN[0], 0.0) << "-1 is the stages', not the terminal reference";
  EXPECT_EQ(iterate(a.get()), iterate(b.get()));
  auto c = fresh(ps_weights_init, ps_weights_set_params);
  EXPECT_NE(iterate(a.get()), iterate(c.get())) << "the reference changes the plan";
  EXPECT_EQ(ps_weights_set_reference(a.get(), -2, y.data()), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(ps_weights_set_reference(a.get(), N + 1, y.data()), PS_WEIGHTS_BAD_ARGUMENT);
}

TEST(OcpPerstage, WeightPerStage) {
  const std::vector<double> W = diag({5, 20, 0.2, 0.1, 0.05}), W2 = diag({50, 1, 0.2, 0.1, 0.05});
  auto a = fresh(ps_weights_init, ps_weights_set_params), b = fresh(ps_weights_init, ps_weights_set_params), c = fresh(ps_weights_init, ps_weights_set_params);
  EXPECT_EQ(ps_weights_set_weight(a.get(), -1, W.data()), 0);
  for (int k = 0; k < N; ++k) EXPECT_EQ(ps_weights_set_weight(b.get(), k, W.data()), 0);
  const std::vector<double> ua = iterate(a.get());
  EXPECT_EQ(ua, iterate(b.get())) << "k = -1 is every stage";
  EXPECT_EQ(ps_weights_set_weight(c.get(), -1, W.data()), 0);
  EXPECT_EQ(ps_weights_set_weight(c.get(), 7, W2.data()), 0);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < NY * NY; ++i)
      EXPECT_EQ(c->W[k * NY * NY + i], (k == 7 ? W2 : W)[i]) << "stage " << k;
  EXPECT_NE(ua, iterate(c.get())) << "stage 7's own weight changes the plan";
  const std::vector<double> WN = diag({1, 2, 3, 4});
  EXPECT_EQ(ps_weights_set_weight(c.get(), N, WN.data()), 0) << "stage N: the terminal weight";
  EXPECT_EQ(c->WN[NYN + 1], 2.0);
  EXPECT_EQ(ps_weights_set_weight(c.get(), N + 1, W.data()), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(ps_weights_set_weight(c.get(), -2, W.data()), PS_WEIGHTS_BAD_ARGUMENT);
  std::vector<double> bad = W;
  bad[3 + NY * 3] = -1;
  EXPECT_EQ(ps_weights_set_weight(c.get(), 4, bad.data()), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(c->W[4 * NY * NY + 3 + NY * 3], W[3 + NY * 3]) << "refused: nothing changed";
}

TEST(OcpPerstage, SharedWeightRefusesOneStage) {
  const std::vector<double> W = diag({5, 20, 0.2, 0.1, 0.05}), WN = diag({1, 2, 3, 4});
  auto s = fresh(ps_shift_init, ps_shift_set_params);
  EXPECT_EQ(ps_shift_set_weight(s.get(), 0, W.data()), PS_SHIFT_BAD_ARGUMENT);
  EXPECT_EQ(ps_shift_set_weight(s.get(), 3, W.data()), PS_SHIFT_BAD_ARGUMENT);
  EXPECT_EQ(s->W[0], 10.0) << "refused: the file's weight kept";
  EXPECT_EQ(ps_shift_set_weight(s.get(), -1, W.data()), 0);
  EXPECT_EQ(s->W[0], 5.0);
  EXPECT_EQ(ps_shift_set_weight(s.get(), N, WN.data()), 0);
  EXPECT_EQ(s->WN[3 + NYN * 3], 4.0);
  // one weight for all stages takes N - 1 fewer NY x NY arrays and, its stage blocks
  // then being the same at every stage (PS_SHIFT_LS_CONST), N - 1 fewer Q_k, S_k, R_k
  // (alignment aside)
  static_assert(PS_SHIFT_LS_CONST && !PS_WEIGHTS_LS_CONST, "the blocks kept once");
  constexpr int NX = PS_SHIFT_NX, NU = PS_SHIFT_NU;
  const size_t blocks = (N - 1) * (NX * NX + NX * NU + NU * NU) * sizeof(double);
  const size_t saved = sizeof(ps_weights_solver) - sizeof(ps_shift_solver);
  EXPECT_GE(saved, (N - 1) * NY * NY * sizeof(double) + blocks);
  EXPECT_LE(saved, (N - 1) * NY * NY * sizeof(double) + blocks + 64);
}

TEST(OcpPerstage, BoundsFromEachStagesParameters) {
  auto s = fresh(ps_weights_init, ps_weights_set_params);
  // the control bounds set at run time: the sides given by umax replace them at prepare
  const double lo = -2, hi = 2;
  EXPECT_EQ(ps_weights_set_control_bounds(s.get(), -1, &lo, &hi), 0);
  for (int k = 0; k <= N; ++k) {
    const double p[2] = {3.0 + k, 0.1 + 0.01 * k};
    ASSERT_EQ(ps_weights_set_params(s.get(), k, p), 0);
  }
  iterate(s.get(), 2);
  for (int k = 0; k < N; ++k) {
    EXPECT_EQ(s->ubu[k * NV], std::fmin(3.0 + k, 30.0)) << "stage " << k;
    EXPECT_EQ(s->lbu[k * NV], -std::fmin(3.0 + k, 30.0)) << "stage " << k;
    EXPECT_EQ(s->lbh[k], -(0.1 + 0.01 * k));
    EXPECT_EQ(s->ubh[k], 2 * (0.1 + 0.01 * k));
    EXPECT_LE(std::fabs(s->u[k * NV]), std::fmin(3.0 + k, 30.0) + 1e-9);
  }
  EXPECT_EQ(s->lbhN[0], -(0.1 + 0.01 * N)) << "node N's parameters for the terminal row";
  // pmax < 0 orders -pmax <= p <= 2 pmax lower > upper: refused, nothing changed
  const double crossing[2] = {5.0, -0.5};
  EXPECT_EQ(ps_weights_set_params(s.get(), 3, crossing), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(ps_weights_set_params(s.get(), -1, crossing), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(ps_weights_set_params(s.get(), N, crossing), PS_WEIGHTS_BAD_ARGUMENT);
  EXPECT_EQ(s->p[3 * 2 + 1], 0.1 + 0.01 * 3);
  const double zero[2] = {5.0, 0.0};  // lower == upper: allowed
  EXPECT_EQ(ps_weights_set_params(s.get(), 3, zero), 0);
}

// The time-varying data of sample t's stage k: reference and (umax, pmax).
std::vector<double> ref_at(int t) { return {0.1 * std::sin(0.3 * t), 0, 0, 0, 0}; }
std::vector<double> par_at(int t) { return {4.0 + 2.0 * std::sin(0.2 * t), 0.3}; }

TEST(OcpPerstage, ShiftMovesReferencesAndParams) {
  // a: the option moves the data, the caller sets only the new horizon's end; b: the
  // caller sets every stage each sample. Same data, so the same controls, bit for bit.
  auto a = fresh(ps_shift_init, ps_shift_set_params), b = fresh(ps_shift_init, ps_shift_set_params);
  auto set_all = [](ps_shift_solver* s, int t) {
    for (int k = 0; k < N; ++k) ASSERT_EQ(ps_shift_set_reference(s, k, ref_at(t + k).data()), 0);
    for (int k = 0; k <= N; ++k) ASSERT_EQ(ps_shift_set_params(s, k, par_at(t + k).data()), 0);
  };
  set_all(a.get(), 0);
  std::vector<double> x = kX0, ua(1), ub(1);
  for (ps_shift_solver* s : {a.get(), b.get()}) ASSERT_EQ(ps_shift_set_state_guess(s, -1, x.data()), 0);
  int reached = 0;
  for (int t = 0; t < 60; ++t) {
    set_all(b.get(), t);
    ASSERT_EQ(ps_shift_prepare(a.get()), 0) << t;
    ASSERT_EQ(ps_shift_prepare(b.get()), 0) << t;
    ASSERT_EQ(ps_shift_feedback(a.get(), x.data(), ua.data()), 0) << t;
    ASSERT_EQ(ps_shift_feedback(b.get(), x.data(), ub.data()), 0) << t;
    ASSERT_EQ(ua[0], ub[0]) << "sample " << t;
    EXPECT_LE(std::fabs(ua[0]), par_at(t)[0] + 1e-9) << "stage 0's umax, sample " << t;
    reached += std::fabs(std::fabs(ua[0]) - par_at(t)[0]) < 1e-9;
    const std::vector<double> last(a->yref + (N - 1) * NY, a->yref + N * NY),
        second(a->yref + NY, a->yref + 2 * NY), pN(a->p + 2 * N, a->p + 2 * N + 2);
    ps_shift_shift(a.get());
    ps_shift_shift(b.get());
    EXPECT_EQ(std::vector<double>(a->yref, a->yref + NY), second) << "stage 0 gets stage 1's";
    EXPECT_EQ(std::vector<double>(a->yref + (N - 1) * NY, a->yref + N * NY), last)
        << "the last stage keeps its own";
    EXPECT_EQ(std::vector<double>(a->p + 2 * N, a->p + 2 * N + 2), pN) << "node N keeps its own";
    ASSERT_EQ(ps_shift_set_reference(a.get(), N - 1, ref_at(t + N).data()), 0);
    ASSERT_EQ(ps_shift_set_params(a.get(), N, par_at(t + 1 + N).data()), 0);
    x.assign(ps_shift_get_state(a.get(), 0), ps_shift_get_state(a.get(), 0) + 4);  // the plant: the plan
  }
  EXPECT_GT(reached, 0) << "the force bound by umax_k is reached in the loop";
  // without the option the data stays where it was set
  auto c = fresh(ps_weights_init, ps_weights_set_params);
  for (int k = 0; k < N; ++k) ASSERT_EQ(ps_weights_set_reference(c.get(), k, ref_at(k).data()), 0);
  const std::vector<double> before(c->yref, c->yref + N * NY), pbefore(c->p, c->p + 2 * (N + 1));
  iterate(c.get(), 1);
  ps_weights_shift(c.get());
  EXPECT_EQ(std::vector<double>(c->yref, c->yref + N * NY), before);
  EXPECT_EQ(std::vector<double>(c->p, c->p + 2 * (N + 1)), pbefore);
}

}  // namespace
