#pragma once
// Fault injection into a generated solver in its closed loop (closed_loop.hpp: an NMPC
// drives a plant of its own model, an MHE is fed its fault-free loop's inputs). The
// faults, over some samples: a measurement entry (an MHE: also the applied control) or
// every stage's reference made NaN, +-Inf, 1e6, 1e10 or 1e300 for 1 or 10 samples; an
// impossible reference (an NMPC: far beyond what the bounds let the plant reach; an
// MHE: a measurement far from what the model predicts) for 20 samples; inverted
// control and constraint bounds; a stale measurement for 10 samples (sensor dropout);
// random finite values spanning +-1e300 (log-uniform magnitudes, random signs, a fixed
// seed) in the measurement, the references or the applied control; a NaN measurement
// with a safe control given by set_fallback_control.
//
// Each run checks, on every sample: the output contract (the control or estimate
// feedback writes is finite and within its hard bounds, the plan it reports finite and
// within the hard bounds, after feedback and after shift, whatever the status); while
// the fault lasts, a non-finite or implausible input refused with its status; after
// it, a usable status (SOLVED, QP_ITERATION_LIMIT) for good within 3 samples without a
// call from the user (where the fault-free loop had one); at the end, the closed loop
// back at the fault-free run's: every state (an MHE: every entry of its estimate)
// within 10 % of that state's range in the fault-free run (1 + its largest magnitude
// there) of the fault-free run's final one. The runs at 1 and 2 threads give bitwise
// the same outputs, statuses, plans and plant states, failures included.
#include <cstdio>
#include <map>
#include <random>

#include "closed_loop.hpp"
#include "plan_property.hpp"

namespace rtigen::test {

enum class Target {
  None, Measurement, AppliedControl, Reference, Stale, InvertedBounds,
  RandomMeasurement, RandomReference, RandomApplied
};

struct Fault {
  Target target;
  double value;
  int length;
  std::string name;
  bool safe_control = false;  // a safe control given with set_fallback_control
  // an NMPC's loop open: the fault-free loop's measurements replayed with the fault (a
  // finite, plausible-looking input the controller follows drives the plant wherever
  // it says; what counts there is the solver's recovery)
  bool replay = false;
};

// A fault starts at sample kStart and lasts its length; every run goes on for kAfter
// samples after it clears, so a long fault gets the same time to be undone as a short
// one. The fault-free run is as long as the run of the longest fault (kLongest).
constexpr int kStart = 6, kAfter = 64, kLongest = 20;
inline int samples(const Fault& f) {
  return kStart + (f.target == Target::None ? kLongest : f.length) + kAfter;
}

struct Run {
  std::vector<Part> out;  // per sample: output, status, plan, plant state
  std::vector<std::vector<double>> y, u;  // the inputs feedback was given
  std::vector<int> status;
  std::vector<std::vector<double>> state;  // per sample: plant state (MHE: estimate)
  int recovery = 0;  // unusable samples after the fault's end, up to the last one
  int fallbacks = 0, recoveries = 0, contract = 0;
  std::map<int, int> unusable;  // statuses that wrote the fallback: their counts
};

// A value spanning +-1e300: a random sign, then a decade from 1e-3 to 1e300.
inline double wild(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> decade(-3, 300);
  return (rng() & 1 ? -1 : 1) * std::pow(10.0, decade(rng));
}

inline bool refusable(double v) { return !(std::fabs(v) <= 1e8); }
inline bool usable(int st) { return st == 0 || st == 1; }

// The plausibility of stage j's first reference entry (set_reference refuses a value
// outside: the range of the state or control it is, from the file's ranges and bounds).
template <class A>
std::pair<double, double> reference_range(int j) {
  const int n = j < A::N ? A::ny : A::nyn;
  std::vector<double> lo(std::max(n, 1)), hi(lo.size());
  EXPECT_EQ(A::reference_range(j, lo.data(), hi.data()), 0);
  return {lo[0], hi[0]};
}
template <class A>
bool refused_reference(int j, double v) {
  const auto [lo, hi] = reference_range<A>(j);
  return !(v >= lo && v <= hi);
}

// Every stage's first reference entry set to v (random: drawn by wild), checked refused
// where it must be; with restore, the saved references given back.
template <class A>
void set_references(typename A::S& s, double v, bool random, const std::vector<double>& saved,
                    bool restore, std::mt19937_64& rng) {
  for (int j = 0; j <= A::N; ++j) {
    const int n = j < A::N ? A::ny : A::nyn;
    if (n == 0) continue;
    std::vector<double> y(saved.begin() + j * A::ny, saved.begin() + j * A::ny + n);
    const double w = random ? wild(rng) : v;
    if (!restore) y[0] = w;
    const int st = A::set_reference(&s, j, y.data());
    EXPECT_TRUE(refusable(w) <= refused_reference<A>(j, w)) << "a range beyond PLAUSIBLE_MAX";
    if (restore || !refused_reference<A>(j, w))
      EXPECT_EQ(st, 0) << "stage " << j << ", " << w;
    else if (!std::isfinite(w))
      EXPECT_EQ(st, A::NAN_INPUT) << "stage " << j;
    else
      EXPECT_EQ(st, A::IMPLAUSIBLE) << "stage " << j << ", " << w;
  }
}

// Bounds given in the wrong order (the controls', every path constraint's): refused,
// nothing changed.
template <class A>
void inverted_bounds(typename A::S& s) {
  std::vector<double> lo(std::max(A::nup, A::nhp), 1), hi(lo.size(), -1);
  const std::vector<double> u(s.lbu, s.lbu + A::nz), h(s.lbh, s.lbh + A::N * A::nhp);
  EXPECT_EQ(A::set_control_bounds(&s, lo.data(), hi.data()), A::BAD_ARGUMENT);
  EXPECT_TRUE(std::equal(u.begin(), u.end(), s.lbu));
  if (A::nh > 0) {
    EXPECT_EQ(A::set_constraint_bounds(&s, -1, lo.data(), hi.data()), A::BAD_ARGUMENT);
    EXPECT_TRUE(std::equal(h.begin(), h.end(), s.lbh));
  }
}

// The output contract of one sample (the file's comment).
template <class A>
void check_contract(const typename A::S& s, const std::vector<double>& out,
                    const std::vector<StateBound>& bounds, const char* when, int k, int st,
                    Run& run) {
  const std::string at = std::string(when) + " of sample " + std::to_string(k) + ", " +
                         A::status(st);
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out[i])) << at << ": output " << i;
    if (!A::mhe) ASSERT_TRUE(within(out[i], s.lbu[i], s.ubu[i])) << at << ": u0[" << i << "]";
  }
  if (A::mhe)
    for (const StateBound& b : bounds)
      if (b.terminal)
        ASSERT_TRUE(within(out[b.state], s.lbhN[b.row], s.ubhN[b.row]))
            << at << ": estimate of state " << b.state << " = " << out[b.state];
  const std::string plan = plan_violation<A>(s, bounds);
  ASSERT_TRUE(plan.empty()) << at << ": the plan's " << plan;
  ++run.contract;
}

// The control a safe-control case gives: 0 clamped to the bounds.
template <class A>
std::vector<double> safe_control(const typename A::S& s) {
  std::vector<double> u(A::nup);
  for (int i = 0; i < A::nup; ++i) u[i] = std::min(std::max(0.0, s.lbu[i]), s.ubu[i]);
  return u;
}

// The measurement and applied control of sample k: the plant's state (an NMPC) or the
// fault-free loop's (an MHE; the fault-free loop itself: the solver's prediction), with
// the fault of that sample.
template <class A>
void sample_inputs(const typename A::S& s, const Fault& f, const Run* nominal,
                   const std::vector<double>& plant, int k, std::vector<double>& y,
                   std::vector<double>& u, std::vector<double>& stale, std::mt19937_64& rng) {
  if (A::mhe) {
    y = nominal ? nominal->y[k] : measurement<A>(s, k);
    u = nominal ? nominal->u[k] : applied_control<A>(s, k);
  } else if (f.replay) {
    y = nominal->y[k];
    u.assign(A::nup, 0.0);
  } else {
    y = plant;
    u.assign(A::nup, 0.0);
  }
  if (k == kStart) stale = y;
  if (k < kStart || k >= kStart + f.length) return;
  switch (f.target) {
    case Target::Measurement: y[std::min<int>(1, y.size() - 1)] = f.value; break;
    case Target::AppliedControl: if (!u.empty()) u[0] = f.value; break;
    case Target::Stale: y = stale; break;
    case Target::RandomMeasurement:
      for (double& v : y)
        if (rng() & 1) v = wild(rng);
      break;
    case Target::RandomApplied:
      for (double& v : u) v = wild(rng);
      break;
    default: break;
  }
}

// One closed loop with fault f (Target::None: the fault-free one, nominal = 0).
template <class A>
Run run_loop(const Fault& f, int threads, const Run* nominal,
             const std::vector<StateBound>& bounds) {
  Run run;
  auto s = fresh<A>(threads);
  apply_guesses<A>(*s);
  std::mt19937_64 rng(29);
  const int end = kStart + f.length;
  std::vector<double> saved, plant(s->x, s->x + A::nx), stale, y, u;
  for (int i = 0; i < A::nx; ++i) plant[i] = wobble(0, i, plant[i]);
  const bool refs = f.target == Target::Reference || f.target == Target::RandomReference;
  if (f.safe_control) EXPECT_EQ(A::set_fallback_control(s.get(), safe_control<A>(*s).data()), 0);
  for (int k = 0; k < samples(f); ++k) {
    const bool during = k >= kStart && k < end;
    if (k == kStart) saved.assign(s->yref, s->yref + A::N * A::ny);
    if (k == kStart) saved.insert(saved.end(), s->yrefN, s->yrefN + A::nyn);
    if (refs && (during || k == end))
      set_references<A>(*s, f.value, f.target == Target::RandomReference, saved, k == end, rng);
    if (f.target == Target::InvertedBounds && k == kStart) inverted_bounds<A>(*s);
    const int rec0 = s->recoveries;
    const int pst = A::prepare(s.get());
    sample_inputs<A>(*s, f, nominal, plant, k, y, u, stale, rng);
    std::vector<double> out(A::mhe ? A::nx : A::nup, std::nan(""));
    const int st = A::feedback(s.get(), y.data(), u.data(), out.data());
    check_contract<A>(*s, out, bounds, "feedback", k, st, run);
    if (::testing::Test::HasFatalFailure()) return run;
    const bool input = f.target == Target::Measurement || f.target == Target::AppliedControl;
    if (during && input && refusable(f.value))
      EXPECT_TRUE(st == A::NAN_INPUT || st == A::IMPLAUSIBLE)
          << "sample " << k << ": " << A::status(st);
    if (!usable(st)) ++run.unusable[st];
    if (std::getenv("FAULT_TRACE") && f.name == std::getenv("FAULT_TRACE")) {
      std::printf("k %2d prep %d (+%d) fb %d qp %d it %d u %g plant", k, pst, s->recoveries - rec0, st, (int)s->qp_status, (int)s->qp_iterations, out[0]);
      for (double v : plant) std::printf(" %.3g", v);
      std::printf("\n");
    }
    if (f.safe_control && !usable(st))
      EXPECT_TRUE(out == safe_control<A>(*s)) << "sample " << k << ": not the safe control";
    if (nominal && k >= end && !usable(st) && usable(nominal->status[k]))
      run.recovery = k - end + 1;
    const std::string n = std::to_string(k);
    run.out.push_back({"output " + n, out});
    run.out.push_back({"status " + n, {static_cast<double>(st)}});
    run.out.push_back(part(("plan x " + n).c_str(), s->x));
    run.out.push_back(part(("plan u " + n).c_str(), s->u));
    run.out.push_back({"plant " + n, plant});
    run.y.push_back(y);
    run.u.push_back(u);
    run.status.push_back(st);
    if (!A::mhe && !f.replay) plant_step(A::model(), A::interval(), out.data(), s->p, plant);
    run.state.push_back(A::mhe ? out : plant);
    A::shift(s.get());
    check_contract<A>(*s, out, bounds, "shift", k, st, run);
    if (::testing::Test::HasFatalFailure()) return run;
  }
  run.fallbacks = s->fallbacks;
  run.recoveries = s->recoveries;
  return run;
}

// The assertions on a faulty run against the fault-free one (the file's comment).
template <class A>
void check_run(const Fault& f, const Run& run, const Run& nominal) {
  // an MHE keeps an accepted measurement or control in its window for N samples: its
  // fault lasts until the input leaves it
  const bool in_window = A::mhe && f.target != Target::InvertedBounds;
  const int allowed = 3 + (in_window ? A::N : 0);
  std::string seq;  // the statuses from the fault's start, for the message
  for (int k = kStart; k < samples(f); ++k) seq += " " + std::to_string(run.status[k]);
  EXPECT_LE(run.recovery, allowed) << "usable for good only " << run.recovery
                                   << " samples after the fault; statuses from its start:" << seq;
  if (f.replay) return;
  const std::vector<double>& end = run.state.back();
  const std::size_t last = run.state.size() - 1;  // the fault-free run at the same sample
  for (int i = 0; i < A::nx; ++i) {
    double range = 1;
    for (std::size_t k = 0; k <= last; ++k)
      range = std::max(range, 1 + std::fabs(nominal.state[k][i]));
    const double ref = nominal.state[last][i];
    EXPECT_LE(std::fabs(end[i] - ref), 0.1 * range)
        << (A::mhe ? "estimate" : "plant state") << " " << i << " at the end: " << end[i]
        << " against " << ref << " without the fault; statuses from its start:" << seq;
  }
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
  // a reference the solver takes (within its plausibility) is followed: replayed
  for (const auto& [t, tname] : targets)
    for (int v = 0; v < 6; ++v)
      for (int len : {1, 10})
        list.push_back({t, values[v], len, tname + " " + names[v] + " x" + std::to_string(len),
                        false,
                        !A::mhe && (t == Target::Reference ? !refused_reference<A>(0, values[v])
                                                           : !refusable(values[v]))});
  if (A::mhe)
    list.push_back({Target::Measurement, 1e3, kLongest, "impossible measurement x20"});
  else  // far beyond the bounds, within the plausibility: taken
    list.push_back({Target::Reference, std::min(1e3, reference_range<A>(0).second), kLongest,
                    "impossible reference x20", false, true});
  list.push_back({Target::InvertedBounds, 0, 1, "inverted bounds"});
  list.push_back({Target::Stale, 0, 10, "stale measurement x10"});
  list.push_back({Target::RandomMeasurement, 0, 12, "random measurement x12"});
  if (A::mhe)
    list.push_back({Target::RandomApplied, 0, 12, "random applied control x12"});
  else
    list.push_back({Target::RandomReference, 0, 12, "random references x12", false, true});
  if (!A::mhe)
    list.push_back({Target::Measurement, std::nan(""), 10, "NaN x10, safe control", true});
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
  EXPECT_EQ(A::set_weight(s.get(), -1, neg.data()), A::BAD_ARGUMENT) << "W = -W";
  EXPECT_EQ(A::set_weight(s.get(), -1, zero.data()), A::BAD_ARGUMENT) << "W = 0";
  EXPECT_TRUE(std::equal(W.begin(), W.end(), s->W)) << "the refused weight changed W";
  EXPECT_EQ(A::set_weight(s.get(), -1, W.data()), 0) << "the file's own weight";
  bool positive = false;  // a terminal weight with a positive diagonal entry, negated
  for (int i = 0; i < A::nyn; ++i) positive = positive || s->WN[i + A::nyn * i] > 0;
  if (positive) {
    std::vector<double> WN(s->WN, s->WN + A::nyn * A::nyn);
    for (double& w : WN) w = -w;
    EXPECT_EQ(A::set_weight(s.get(), A::N, WN.data()), A::BAD_ARGUMENT) << "WN = -WN";
  }
}

// Half `half` (0 or 1) of the fault cases (every other one: two tests that ctest runs
// side by side), the weights with the first.
template <class A>
void check_faults(int half) {
  if (half == 0) check_weights<A>();
  const auto bounds = hard_state_bounds(A::header, A::model());
  const Run nominal = run_loop<A>({Target::None, 0, 0, "fault-free"}, 1, nullptr, bounds);
  if (::testing::Test::HasFatalFailure()) return;
  int cases = 0, samples = 0, fallbacks = 0, recoveries = 0, worst = 0;
  std::map<int, int> unusable;
  const std::vector<Fault> list = faults<A>();
  for (std::size_t c = half; c < list.size(); c += 2) {
    const Fault& f = list[c];
    SCOPED_TRACE(std::string(A::name) + ": " + f.name);
    const Run one = run_loop<A>(f, 1, &nominal, bounds);
    if (::testing::Test::HasFatalFailure()) return;
    const Run two = run_loop<A>(f, 2, &nominal, bounds);
    if (::testing::Test::HasFatalFailure()) return;
    EXPECT_TRUE(same_bits(one.out, two.out)) << "1 thread against 2";
    check_run<A>(f, one, nominal);
    std::string kinds;
    for (const auto& [st, n] : one.unusable) {
      kinds += " " + std::string(A::status(st)) + " " + std::to_string(n);
      unusable[st] += n;
    }
    std::printf("%s | %-28s | usable for good after %2d | fallbacks %2d:%s | re-initialised %2d\n",
                A::name, f.name.c_str(), one.recovery, one.fallbacks, kinds.c_str(),
                one.recoveries);
    ++cases;
    samples += one.contract + two.contract;
    fallbacks += one.fallbacks;
    recoveries += one.recoveries;
    worst = std::max(worst, one.recovery);
  }
  std::string kinds;
  for (const auto& [st, n] : unusable) kinds += " " + std::string(A::status(st)) + " " + std::to_string(n);
  std::printf("%s: %d fault cases (%zu hard state bounds), %d checks of the contract, %d "
              "fallbacks (%s ), %d plans re-initialised, slowest recovery %d samples\n",
              A::name, cases, bounds.size(), samples, fallbacks, kinds.c_str(), recoveries, worst);
}

}  // namespace rtigen::test
