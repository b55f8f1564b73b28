#pragma once
// The plan property of a generated solver: nothing survives from one sample into the next
// but the plan and its warm starts. Two solvers whose plans are equal give bitwise the same
// QP (Hessian, gradient, rows, bounds) from prepare and the same output from feedback,
// whatever else their history left in them; and prepare called twice on the same plan
// gives the same QP twice. A term that is accumulated instead of written (the slacks'
// gradient once was: its L1 weight grew by l1 every sample) fails it.
//
// "The plan" is what a sample legitimately hands to the next (copy_plan below): the
// user's data (references, weights, bounds, parameters), the trajectory x, u (with the
// slacks), the integrators' warm starts (stage values and Newton factorisations), the
// QP's active set, for an MHE, the arrival cost, with input rates u_{-1} and the control
// feedback wrote, and the last good plan fault recovery starts from. The check runs a loop of
// prepare / feedback / shift, and at some samples compares the solver with a freshly
// initialised one given its plan, at 1, 2 and 3 threads (3: more than the struct's
// integrator scratches, THREADS_MAX 2, so the preparation runs 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace rtigen::test {

template <class T, std::size_t n>
void copy_array(T (&dst)[n], const T (&src)[n]) {
  std::memcpy(dst, src, sizeof dst);
}

// Input rates' u_{-1} and the control feedback wrote (members of a solver with rates).
template <class S>
auto copy_rates(S& dst, const S& src, int) -> decltype(dst.u_prev, void()) {
  copy_array(dst.u_prev, src.u_prev);
  copy_array(dst.u_applied, src.u_applied);
}
template <class S>
void copy_rates(S&, const S&, long) {}

// The plan of src into dst (see the file's comment); dst's QP workspace keeps its own
// buffers (the workspace points into its solver's arrays, so solvers are never copied
// whole).
template <class A>
void copy_plan(typename A::S& dst, const typename A::S& src) {
  copy_array(dst.x, src.x);
  copy_array(dst.u, src.u);
  copy_array(dst.p, src.p);
  copy_array(dst.yref, src.yref);
  copy_array(dst.yrefN, src.yrefN);
  copy_array(dst.W, src.W);
  copy_array(dst.WN, src.WN);
  copy_array(dst.lbu, src.lbu);
  copy_array(dst.ubu, src.ubu);
  copy_array(dst.lbh, src.lbh);
  copy_array(dst.ubh, src.ubh);
  copy_array(dst.lbhN, src.lbhN);
  copy_array(dst.ubhN, src.ubhN);
  dst.levenberg = src.levenberg;
  dst.w_diag = src.w_diag;
  // the integrators' warm starts, interval by interval
  for (int k = 0; k < A::N; ++k) {
    auto& d = dst.integ.iv[(dst.integ_first + k) % A::N];
    const auto& s = src.integ.iv[(src.integ_first + k) % A::N];
    copy_array(d.K, s.K);
    copy_array(d.M, s.M);
    copy_array(d.piv, s.piv);
    copy_array(d.jq, s.jq);  // read by the quadrature states' Newton update only
    d.warm = s.warm;
    d.lu_valid = s.lu_valid;
    d.lu_block = s.lu_block;
  }
  // the QP's active set
  const int n = src.qp.n, m = src.qp.m;
  dst.qp.nact = src.qp.nact;
  std::memcpy(dst.qp.act, src.qp.act, sizeof(int) * n);
  std::memcpy(dst.qp.side, src.qp.side, sizeof(int) * n);
  std::memcpy(dst.qp.cstate, src.qp.cstate, sizeof(int) * (n + m));  // act's marks
  if constexpr (A::mhe) {
    copy_array(dst.Pa, src.Pa);
    copy_array(dst.xbar, src.xbar);
  }
  copy_rates(dst, src, 0);
  // the last good plan (the last successful prepare's, shifted with the plan) and the
  // mark that the next prepare starts from it: what a failed sample hands to the next
  copy_array(dst.good_x, src.good_x);
  copy_array(dst.good_u, src.good_u);
  copy_array(dst.good_Pa, src.good_Pa);
  copy_array(dst.good_xbar, src.good_xbar);
  dst.good_valid = src.good_valid;
  copy_array(dst.x_meas, src.x_meas);  // the held state a recovery starts from
  dst.have_meas = src.have_meas;
  dst.recover = src.recover;
  dst.retried = src.retried;
}

// A named array of what prepare or feedback produced.
struct Part {
  std::string name;
  std::vector<double> v;
};

template <class T, std::size_t n>
Part part(const char* name, const T (&a)[n]) {
  Part p{name, {}};
  for (std::size_t i = 0; i < n; ++i) p.v.push_back(static_cast<double>(a[i]));
  return p;
}

// The upper triangle (column-major), the half of the Hessian the QP reads.
inline Part upper(const char* name, const double* H, int n) {
  Part p{name, {}};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) p.v.push_back(H[i + n * j]);
  return p;
}

// The QP data prepare leaves for feedback.
template <class A>
std::vector<Part> qp_data(const typename A::S& s) {
  std::vector<Part> d;
  if constexpr (A::mhe) {
    const int n = static_cast<int>(sizeof s.gm / sizeof s.gm[0]);
    d = {upper("H", s.Hm, n), part("g", s.gbase), part("Gy", s.Gy), part("A", s.Am),
         part("lbz", s.lbzm), part("ubz", s.ubzm), part("lbA", s.lbAm), part("ubA", s.ubAm),
         part("scales", s.cs), part("row scales", s.rs)};
  } else {
    d = {upper("H", s.Hc, A::nz), part("g0", s.g0), part("G", s.G), part("A", s.Ac),
         part("AX0", s.AX0), part("lbA0", s.lbA0), part("ubA0", s.ubA0), part("lbz", s.lbz),
         part("ubz", s.ubz)};
  }
  d.push_back({"factor status", {static_cast<double>(s.qp_factor_status)}});
  return d;
}

// The plan and the QP's answer after feedback.
template <class A>
std::vector<Part> feedback_data(const typename A::S& s, const std::vector<double>& out,
                                int status) {
  std::vector<Part> d = {part("x", s.x), part("u", s.u), {"out", out},
                         {"status", {static_cast<double>(status)}}};
  if (status == 0 || status == 1)  // the step taken (SOLVED, QP_ITERATION_LIMIT)
    d.push_back({"qp z", std::vector<double>(s.qp.z, s.qp.z + s.qp.n)});
  return d;
}

// Bitwise equality, naming the first entry that differs.
inline ::testing::AssertionResult same_bits(const std::vector<Part>& a,
                                            const std::vector<Part>& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Part &p = a[k], &q = b[k];
    for (std::size_t i = 0; i < p.v.size(); ++i)
      if (std::memcmp(&p.v[i], &q.v[i], sizeof(double)) != 0)
        return ::testing::AssertionFailure()
               << p.name << "[" << i << "]: " << p.v[i] << " against " << q.v[i];
  }
  return ::testing::AssertionSuccess();
}

// The measurement the loop feeds: NMPC, the plan's x_0 (the state the last sample
// predicted) slightly disturbed; MHE, the predicted measurement of node N (residual plus
// the reference it was formed with, after prepare) slightly disturbed, and the plan's
// last control as the applied one.
inline double wobble(int k, int i, double v) {
  return v + 1e-3 * (1.0 + std::fabs(v)) * std::sin(0.9 * k + 1.3 * i);
}

template <class A>
std::vector<double> measurement(const typename A::S& s, int k) {
  std::vector<double> y;
  if constexpr (A::mhe) {
    const int stride = A::ny > A::nyn ? A::ny : A::nyn;
    for (int i = 0; i < A::nyn; ++i)
      y.push_back(wobble(k, i, s.res[A::N * stride + i] + s.yrefN[i]));
  } else {
    for (int i = 0; i < A::nx; ++i) y.push_back(wobble(k, i, s.x[i]));
  }
  return y;
}

template <class A>
std::vector<double> applied_control(const typename A::S& s, int k) {
  std::vector<double> u;
  for (int i = 0; i < A::nup; ++i) u.push_back(wobble(k, 7 + i, s.u[(A::N - 1) * A::nv + i]));
  return u;
}

// The guesses of initial_guesses.txt for solver `name`: x, params, u (each may be empty).
inline std::vector<std::vector<double>> initial_guesses(const std::string& name) {
  std::ifstream in(std::string(RTIGEN_SOURCE_DIR) + "/tests/every_model/initial_guesses.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(name + ":", 0) != 0) continue;
    std::vector<std::vector<double>> parts(1);
    std::istringstream words(line.substr(name.size() + 1));
    for (std::string w; words >> w;) {
      if (w == "|")
        parts.emplace_back();
      else
        parts.back().push_back(std::stod(w));
    }
    parts.resize(3);
    return parts;
  }
  return {{}, {}, {}};
}

// An MHE's window starts with the measurements its guess predicts (the residuals of a
// first prepare added to the references they were formed with), as a window filled by a
// plant would: zeros there would be measurements far from its guess.
template <class A>
void apply_guesses(typename A::S& s) {
  auto g = initial_guesses(A::name);
  // a line shorter than the solver's sizes (an MHE's controls include its Huber splits)
  // is padded with zeros: the setters read the full size
  if (!g[0].empty()) g[0].resize(A::nx);
  if (!g[1].empty()) g[1].resize(A::np);
  if (!g[2].empty()) g[2].resize(A::nup);
  if (!g[0].empty()) ASSERT_EQ(A::set_state_guess(&s, g[0].data()), 0);
  if (!g[1].empty()) ASSERT_EQ(A::set_params(&s, g[1].data()), 0);
  if (!g[2].empty()) ASSERT_EQ(A::set_control_guess(&s, g[2].data()), 0);
  if constexpr (A::mhe) {
    const int stride = A::ny > A::nyn ? A::ny : A::nyn;
    ASSERT_EQ(A::prepare(&s), 0);
    for (int k = 0; k <= A::N; ++k) {
      std::vector<double> y;
      for (int i = 0; i < (k < A::N ? A::ny : A::nyn); ++i)
        y.push_back(s.res[k * stride + i] + (k < A::N ? s.yref[k * A::ny + i] : s.yrefN[i]));
      ASSERT_EQ(A::set_reference(&s, k, y.data()), 0);
    }
  }
}

template <class A>
std::unique_ptr<typename A::S> fresh(int threads) {
  auto s = std::make_unique<typename A::S>();
  EXPECT_EQ(A::init(s.get()), 0);
  EXPECT_EQ(A::set_threads(s.get(), threads), 0);
  return s;
}

// At sample k of the loop, before its prepare: a fresh solver given a's plan, and a's
// own second prepare on its plan, against a's first; then feedback on both.
template <class A>
void check_sample(typename A::S& a, int k, int threads_b) {
  SCOPED_TRACE(std::string(A::name) + ", sample " + std::to_string(k) + ", fresh solver at " +
               std::to_string(threads_b) + " thread(s)");
  auto b = fresh<A>(threads_b);
  auto plan = fresh<A>(1);  // a's plan, kept to give it back after its first prepare
  copy_plan<A>(*b, a);
  copy_plan<A>(*plan, a);
  const int sa = A::prepare(&a);
  const std::vector<Part> da = qp_data<A>(a);
  const int sb = A::prepare(b.get());
  ASSERT_EQ(sa, sb) << A::status(sa) << " against " << A::status(sb);
  // a failed prepare leaves no QP (feedback refuses it): only the statuses count then
  if (sa == 0)
    EXPECT_TRUE(same_bits(da, qp_data<A>(*b))) << "prepare: a fresh solver with the same plan";
  copy_plan<A>(a, *plan);
  ASSERT_EQ(A::prepare(&a), sa);
  if (sa == 0) EXPECT_TRUE(same_bits(da, qp_data<A>(a))) << "prepare called again on the same plan";
  const std::vector<double> y = measurement<A>(a, k), ua = applied_control<A>(a, k);
  std::vector<double> oa(A::mhe ? A::nx : A::nup), ob(oa.size());
  const int fa = A::feedback(&a, y.data(), ua.data(), oa.data());
  const int fb = A::feedback(b.get(), y.data(), ua.data(), ob.data());
  EXPECT_TRUE(same_bits(feedback_data<A>(a, oa, fa), feedback_data<A>(*b, ob, fb)))
      << "feedback after the same plan: " << A::status(fa) << " against " << A::status(fb);
}

template <class A>
void check_plan_property() {
  auto a = fresh<A>(1);
  apply_guesses<A>(*a);
  const int checks[] = {0, 1, 5, 200, 500};
  int solved = 0, prepared = 0, samples = 0;
  for (int k = 0, next = 0; k <= 500; ++k) {
    if (k == checks[next]) {
      check_sample<A>(*a, k, k == 200 ? 2 : k == 500 ? 3 : 1); // 3: above THREADS_MAX (2)
      ++next;
      if (::testing::Test::HasFailure()) return;
    } else {
      prepared += A::prepare(a.get()) == 0;
      const std::vector<double> y = measurement<A>(*a, k), ua = applied_control<A>(*a, k);
      std::vector<double> out(A::mhe ? A::nx : A::nup);
      solved += A::feedback(a.get(), y.data(), ua.data(), out.data()) == 0;
      ++samples;
    }
    A::shift(a.get());
  }
  std::printf("%s: %d of %d loop samples prepared, %d solved\n", A::name, prepared, samples,
              solved);
  // a loop that mostly fails would check little: a model whose zero state is no point to
  // linearise at needs its guesses in initial_guesses.txt
  EXPECT_GE(solved, 0.9 * samples) << "the loop solved too few samples to check anything";
}

}  // namespace rtigen::test
