#pragma once
// Fault injection into a generated solver: the inputs of a fault-free loop (its
// measurements and applied controls, replayed as the plant's) with a fault over some
// samples: a measurement entry (an MHE: also the applied control) or every stage's
// reference made NaN, +-Inf, 1e6, 1e10 or 1e300 for 1 or 10 samples; inverted control
// bounds; a stale measurement for 10 samples; random finite values spanning +-1e300.
// Each run checks, on every sample, the output contract (the control or estimate
// feedback writes is finite, a control within stage 0's bounds); while the fault lasts,
// a non-finite or implausible input refused with its status; after it, SOLVED again
// within 3 samples without a call from the user (where the fault-free loop solved those
// samples); and the runs at 1 and 2 threads bitwise the same, failures included.
#include <cstdio>
#include <random>

#include "plan_property.hpp"

namespace rtigen::test {

enum class Target { Measurement, AppliedControl, Reference, Stale, InvertedBounds, Random };

struct Fault {
  Target target;
  double value;
  int length;
  std::string name;
};

constexpr int kSamples = 32, kStart = 6;

struct Inputs {
  std::vector<std::vector<double>> y, u;
  std::vector<int> status;
};

struct Run {
  std::vector<Part> out;  // per sample: the output and the status
  int recovery = 0;       // non-SOLVED samples after the fault's end, up to the last one
  int fallbacks = 0, recoveries = 0, contract = 0;
};

// The fault-free loop's inputs (plan_property.hpp's measurement and control).
template <class A>
Inputs nominal_inputs() {
  Inputs in;
  auto s = fresh<A>(1);
  apply_guesses<A>(*s);
  for (int k = 0; k < kSamples; ++k) {
    A::prepare(s.get());
    in.y.push_back(measurement<A>(*s, k));
    in.u.push_back(applied_control<A>(*s, k));
    std::vector<double> out(A::mhe ? A::nx : A::nup);
    in.status.push_back(A::feedback(s.get(), in.y[k].data(), in.u[k].data(), out.data()));
    A::shift(s.get());
  }
  return in;
}

// A value spanning +-1e300: sign, then a decade from 1e-3 to 1e300.
inline double wild(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> decade(-3, 300);
  return (rng() & 1 ? -1 : 1) * std::pow(10.0, decade(rng));
}

inline bool refusable(double v) { return !(std::fabs(v) <= 1e8); }

// The user's reference calls of a reference fault: every stage's first entry set to v
// at its start, the saved references given back at its end.
template <class A>
void reference_fault(typename A::S& s, double v, const std::vector<double>& saved, bool start) {
  for (int j = 0; j <= A::N; ++j) {
    const int n = j < A::N ? A::ny : A::nyn;
    if (n == 0) continue;
    std::vector<double> y(saved.begin() + j * A::ny, saved.begin() + j * A::ny + n);
    if (start) y[0] = v;
    const int st = A::set_reference(&s, j, y.data());
    if (!start)
      EXPECT_EQ(st, 0);
    else if (v != v || std::isinf(v))
      EXPECT_EQ(st, A::NAN_INPUT) << "stage " << j;
    else if (refusable(v))
      EXPECT_EQ(st, A::IMPLAUSIBLE) << "stage " << j;
  }
}

// The control bounds given in the wrong order: refused, nothing changed.
template <class A>
void inverted_bounds(typename A::S& s) {
  if constexpr (!A::mhe) {
    std::vector<double> lo(A::nup), hi(A::nup), before(s.lbu, s.lbu + A::nz);
    for (int i = 0; i < A::nup; ++i) {
      lo[i] = 1;
      hi[i] = -1;
    }
    EXPECT_EQ(A::set_control_bounds(&s, lo.data(), hi.data()), A::BAD_ARGUMENT);
    EXPECT_TRUE(std::equal(before.begin(), before.end(), s.lbu));
  }
}

// The output contract of one sample.
template <class A>
void check_contract(const typename A::S& s, const std::vector<double>& out, int k, int st,
                    Run& run) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out[i])) << "sample " << k << ", output " << i << ", "
                                       << A::status(st);
    if (!A::mhe) {
      EXPECT_GE(out[i], s.lbu[i]) << "sample " << k << ", " << A::status(st);
      EXPECT_LE(out[i], s.ubu[i]) << "sample " << k << ", " << A::status(st);
    }
  }
  ++run.contract;
}

template <class A>
Run run_fault(const Inputs& in, const Fault& f, int threads) {
  Run run;
  auto s = fresh<A>(threads);
  apply_guesses<A>(*s);
  std::mt19937_64 rng(29);
  const int end = kStart + f.length;
  std::vector<double> saved;
  for (int k = 0; k < kSamples; ++k) {
    const bool during = k >= kStart && k < end;
    if (k == kStart) saved.assign(s->yref, s->yref + A::N * A::ny);
    if (k == kStart) saved.insert(saved.end(), s->yrefN, s->yrefN + A::nyn);
    if (f.target == Target::Reference && (k == kStart || k == end))
      reference_fault<A>(*s, f.value, saved, k == kStart);
    if (f.target == Target::InvertedBounds && k == kStart) inverted_bounds<A>(*s);
    A::prepare(s.get());
    std::vector<double> y = in.y[k], u = in.u[k];
    if (during && f.target == Target::Measurement) y[std::min<int>(1, y.size() - 1)] = f.value;
    if (during && f.target == Target::AppliedControl && !u.empty()) u[0] = f.value;
    if (during && f.target == Target::Stale) y = in.y[kStart];
    if (during && f.target == Target::Random)
      for (double& v : y)
        if (rng() & 1) v = wild(rng);
    std::vector<double> out(A::mhe ? A::nx : A::nup, std::nan(""));
    const int st = A::feedback(s.get(), y.data(), u.data(), out.data());
    check_contract<A>(*s, out, k, st, run);
    if (::testing::Test::HasFatalFailure()) return run;
    const bool input_fault = f.target == Target::Measurement || f.target == Target::AppliedControl;
    if (during && input_fault && refusable(f.value))
      EXPECT_TRUE(st == A::NAN_INPUT || st == A::IMPLAUSIBLE)
          << "sample " << k << ": " << A::status(st);
    // recovered: usable from then on wherever the fault-free loop was
    // (usable: SOLVED or QP_ITERATION_LIMIT, the statuses that come with the step)
    if (k >= end && st > 1 && in.status[k] <= 1) run.recovery = k - end + 1;
    run.out.push_back({"sample " + std::to_string(k), out});
    run.out.push_back({"status " + std::to_string(k), {static_cast<double>(st)}});
    A::shift(s.get());
  }
  run.fallbacks = s->fallbacks;
  run.recoveries = s->recoveries;
  // SOLVED again within 3 samples of the fault's end, for good
  // an MHE keeps an accepted measurement in its window for N samples: its fault lasts
  // until the measurement leaves it
  const bool in_window = A::mhe && f.target == Target::Measurement && !refusable(f.value);
  const int allowed = 3 + (in_window ? A::N : 0);
  std::string seq;  // the statuses from the fault's start, for the message
  for (std::size_t k = kStart; k < run.out.size() / 2; ++k)
    seq += " " + std::to_string(static_cast<int>(run.out[2 * k + 1].v[0]));
  EXPECT_LE(run.recovery, allowed) << "SOLVED for good only " << run.recovery
                                   << " samples after the fault; statuses from its start:" << seq;
  return run;
}

template <class A>
std::vector<Fault> faults() {
  std::vector<Fault> list;
  const double values[] = {std::nan(""), HUGE_VAL, -HUGE_VAL, 1e6, 1e10, 1e300};
  const char* names[] = {"NaN", "+Inf", "-Inf", "1e6", "1e10", "1e300"};
  std::vector<std::pair<Target, std::string>> targets = {{Target::Measurement, "measurement"}};
  if (A::mhe)
    targets.push_back({Target::AppliedControl, "applied control"});
  else
    targets.push_back({Target::Reference, "references"});
  for (const auto& [t, tname] : targets)
    for (int v = 0; v < 6; ++v)
      for (int len : {1, 10})
        list.push_back({t, values[v], len, tname + " " + names[v] + " x" + std::to_string(len)});
  list.push_back({Target::InvertedBounds, 0, 1, "inverted bounds"});
  list.push_back({Target::Stale, 0, 10, "stale measurement x10"});
  list.push_back({Target::Random, 0, 12, "random +-1e300 x12"});
  return list;
}

// Weights a least-squares cost cannot have: a negative diagonal entry (W = -W), a stage
// weight of zeros. Refused with BAD_ARGUMENT, the weight kept.
template <class A>
void check_weights() {
  auto s = fresh<A>(1);
  const std::vector<double> W(s->W, s->W + A::ny * A::ny);
  std::vector<double> neg(W), zero(W.size(), 0.0);
  for (double& w : neg) w = -w;
  EXPECT_EQ(A::set_weight(s.get(), 0, neg.data()), A::BAD_ARGUMENT) << "W = -W";
  EXPECT_EQ(A::set_weight(s.get(), 0, zero.data()), A::BAD_ARGUMENT) << "W = 0";
  EXPECT_TRUE(std::equal(W.begin(), W.end(), s->W)) << "the refused weight changed W";
  EXPECT_EQ(A::set_weight(s.get(), 0, W.data()), 0) << "the file's own weight";
  bool positive = false;  // a terminal weight with a positive diagonal entry, negated
  for (int i = 0; i < A::nyn; ++i) positive = positive || s->WN[i + A::nyn * i] > 0;
  if (positive) {
    std::vector<double> WN(s->WN, s->WN + A::nyn * A::nyn);
    for (double& w : WN) w = -w;
    EXPECT_EQ(A::set_weight(s.get(), 1, WN.data()), A::BAD_ARGUMENT) << "WN = -WN";
  }
}

template <class A>
void check_faults() {
  check_weights<A>();
  const Inputs in = nominal_inputs<A>();
  int cases = 0, samples = 0, fallbacks = 0, recoveries = 0, worst = 0;
  for (const Fault& f : faults<A>()) {
    SCOPED_TRACE(std::string(A::name) + ": " + f.name);
    const Run one = run_fault<A>(in, f, 1);
    if (::testing::Test::HasFatalFailure()) return;
    const Run two = run_fault<A>(in, f, 2);
    if (::testing::Test::HasFatalFailure()) return;
    EXPECT_TRUE(same_bits(one.out, two.out)) << "1 thread against 2";
    std::printf("%s | %-26s | SOLVED for good after %2d | fallbacks %2d | re-initialised %2d\n",
                A::name, f.name.c_str(), one.recovery, one.fallbacks, one.recoveries);
    ++cases;
    samples += one.contract + two.contract;
    fallbacks += one.fallbacks;
    recoveries += one.recoveries;
    worst = std::max(worst, one.recovery);
  }
  std::printf("%s: %d fault cases, %d samples against the contract, %d fallbacks, %d plans "
              "re-initialised, slowest recovery %d samples\n",
              A::name, cases, samples, fallbacks, recoveries, worst);
}

}  // namespace rtigen::test
