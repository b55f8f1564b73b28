#include "closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "faults.hpp"
#include "noise.hpp"
#include "plant.hpp"

namespace rtigen::sim {

const char* phase_name(int phase) {
  static const char* const names[kPhaseCount] = {
      "estimator_prepare", "estimator_feedback", "estimator_shift", "controller_prepare",
      "controller_feedback", "controller_shift", "plant"};
  return phase >= 0 && phase < kPhaseCount ? names[phase] : "?";
}

RunOptions run_options(const Scenario& sc, long long seed, int threads, long samples) {
  RunOptions o;
  o.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : sc.seed;
  o.threads = threads > 0 ? threads : sc.threads;
  o.samples = samples > 0 ? samples : sc.samples();
  return o;
}

namespace {

using Clock = std::chrono::steady_clock;

std::int64_t since(Clock::time_point t0) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
}

// A generated solver in memory of its own (max-aligned), initialised.
class SolverInstance {
 public:
  SolverInstance(const rtigen_solver_interface& itf, const char* role) : itf_(itf) {
    std::size_t words = (itf.memory_bytes + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
    buffer_.reset(new std::max_align_t[std::max<std::size_t>(words, 1)]);
    solver_ = itf.placement ? itf.placement(buffer_.get()) : buffer_.get();
    if (!solver_) throw std::runtime_error(std::string(role) + " '" + itf.name + "': placement failed");
    if (int rc = itf.init(solver_); rc != 0)
      throw std::runtime_error(std::string(role) + " '" + itf.name + "': init failed: " +
                               status(rc));
  }
  const rtigen_solver_interface& itf() const { return itf_; }
  void* get() { return solver_; }
  std::string status(int rc) const {
    const char* s = itf_.status_string ? itf_.status_string(rc) : nullptr;
    return s ? s : std::to_string(rc);
  }
  SolverCall stats(int rc) const {
    SolverCall c;
    c.status = rc;
    if (itf_.get_stats) itf_.get_stats(solver_, &c.qp_iterations, &c.kkt, &c.qp_status);
    return c;
  }

 private:
  const rtigen_solver_interface& itf_;
  std::unique_ptr<std::max_align_t[]> buffer_;
  void* solver_ = nullptr;
};

std::vector<std::string> names(const char* const* n, int count, const char* fallback) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i)
    out.push_back(n && n[i] ? n[i] : std::string(fallback) + std::to_string(i));
  return out;
}

// The generated solvers' usable statuses: SOLVED (code 0; a hand-written solver's
// success) and QP_ITERATION_LIMIT (the iterate is finite and within the bounds).
bool usable(const SolverInstance& s, int rc) { return rc == 0 || s.status(rc) == "qp_iteration_limit"; }

// An estimate the NMPC takes: a usable status, or an MHE's IMPLAUSIBLE_INPUT, with which
// it refused the faulty entries of the frame, used the rest and wrote the step's
// estimate (docs/fault_recovery.md); better informed than the previous one propagated,
// which has none of the frame.
bool usable_estimate(const SolverInstance& s, int rc) {
  return usable(s, rc) ||
         (s.itf().kind == RTIGEN_KIND_MHE && s.status(rc) == "implausible_input");
}

bool all_finite(const std::vector<double>& v) {
  for (double a : v)
    if (!std::isfinite(a)) return false;
  return true;
}

}  // namespace

RunLog run_closed_loop(const Scenario& sc, const Setup& st, const RunOptions& opt) {
  const rtigen_model_interface& m = *st.model;
  const int nx = m.nx, nu = m.nu;
  Plant plant(m, sc.substeps, st.plant_params, sc.param_profiles, st.profile_param);
  plant.reset(sc.x0, 0.0, sc.independent0);

  std::unique_ptr<SolverInstance> ctrl, est;
  if (st.controller) ctrl = std::make_unique<SolverInstance>(*st.controller, "controller");
  if (st.estimator) est = std::make_unique<SolverInstance>(*st.estimator, "estimator");
  const rtigen_solver_interface* ci = st.controller;
  const rtigen_solver_interface* ei = st.estimator;

  if (ctrl) {
    if (ci->set_threads) ci->set_threads(ctrl->get(), opt.threads);
    if (ci->np > 0 && ci->set_params) ci->set_params(ctrl->get(), -1, st.ctrl_params.data());
  }
  if (est && ei->set_threads) ei->set_threads(est->get(), opt.threads);
  // [scenario] max_qp_iterations: both solvers' QP cap (check_scenario made sure they
  // have the call)
  if (sc.max_qp_iterations > 0) {
    if (ctrl) st.ctrl_extras.set_max_qp_iterations(ctrl->get(), sc.max_qp_iterations);
    if (est) st.est_extras.set_max_qp_iterations(est->get(), sc.max_qp_iterations);
  }
  auto set_references = [&](int from_stage) {
    if (!ctrl || !ci->set_reference) return;
    if (!sc.yref.empty())
      for (int k = from_stage; k < ci->N; ++k) ci->set_reference(ctrl->get(), k, sc.yref.data());
    if (!sc.yref_terminal.empty()) ci->set_reference(ctrl->get(), ci->N, sc.yref_terminal.data());
  };
  set_references(0);
  // The plan starts at the initial state: a zero guess can lie outside the model's
  // domain (the crane's cable length, a vehicle's speed).
  if (ctrl && ci->set_state_guess) {
    std::vector<double> e0(std::max<std::size_t>(st.estimate_size, nx), 0.0);
    if (est && !sc.xhat0.empty())
      std::copy(sc.xhat0.begin(), sc.xhat0.end(), e0.begin());
    else
      std::copy(plant.x(), plant.x() + nx, e0.begin());
    std::vector<double> xg(ci->nx);
    for (int i = 0; i < ci->nx; ++i)
      xg[i] = st.ctrl_x_from[i] < static_cast<int>(e0.size()) ? e0[st.ctrl_x_from[i]] : 0.0;
    ci->set_state_guess(ctrl->get(), -1, xg.data());
  }

  GaussianNoise act_noise(opt.seed, NoiseStream::actuator, sc.actuator_sigma);
  GaussianNoise sens_noise(opt.seed, NoiseStream::sensor, sc.sensor_sigma);
  Dropout dropout(opt.seed, sc.dropout);

  RunLog log;
  log.nx = nx;
  log.nu = nu;
  log.nxhat = est ? st.estimate_size : 0;
  log.spatial = plant.spatial();
  log.state_names = names(m.state_names, nx, "x");
  log.control_names = names(m.control_names, nu, "u");
  log.estimate_names = st.estimate_names;
  const long N = opt.samples;
  log.t.reserve(N);
  log.independent.reserve(N);
  log.x.reserve(N * nx);
  log.u.reserve(N * nu);
  log.u_applied.reserve(N * nu);
  log.xhat.reserve(N * log.nxhat);
  for (auto& v : log.ns) v.reserve(N);
  if (ctrl) log.ctrl.reserve(N), log.ctrl_status_names.reserve(N);
  if (est) log.est.reserve(N), log.est_status_names.reserve(N);

  // Signals, allocated once.
  std::vector<double> u_prev = sc.u0.empty() ? std::vector<double>(nu, 0.0) : sc.u0;
  std::vector<double> u(nu), ua(nu), estimate(st.estimate_size), y(std::max(st.measurement_size, 1));
  std::vector<double> x0c(ci ? ci->nx : 0), uc(ci ? std::max(ci->nu, 1) : 0);
  std::vector<double> ue(ei ? std::max(ei->nu, 1) : 0, 0.0);
  std::vector<double> y_held, estimate_held;  // the last measurement that arrived
  if (est && !sc.xhat0.empty()) estimate = sc.xhat0;

  // The true value of a plant parameter now (its profile at the current t / s).
  auto plant_param_now = [&](int j) {
    for (std::size_t q = 0; q < sc.param_profiles.size(); ++q)
      if (st.profile_param[q] == j) {
        const ParamProfile& pr = sc.param_profiles[q];
        return pr.value_at(pr.over == "t" ? plant.time() : plant.independent());
      }
    return st.plant_params[j];
  };
  // ... and at a position of the independent variable ahead or behind (a map's preview:
  // road curvature); a profile over t is taken at the current time.
  auto plant_param_at = [&](int j, double where) {
    for (std::size_t q = 0; q < sc.param_profiles.size(); ++q)
      if (st.profile_param[q] == j) {
        const ParamProfile& pr = sc.param_profiles[q];
        return pr.value_at(pr.over == "t" ? plant.time() : where);
      }
    return st.plant_params[j];
  };
  const std::string indep = m.independent ? m.independent : "t";

  // Measurements: the plant's states, or the output functions of the measurement model.
  std::vector<double> xm(st.meas_model ? st.meas_model->nx : 0), um(st.meas_model ? std::max(st.meas_model->nu, 1) : 0),
      pm(st.meas_model ? std::max(st.meas_model->np, 1) : 0);
  auto measure = [&](const double* x, const std::vector<double>& u_applied) {
    if (!st.meas_model) {
      for (std::size_t i = 0; i < st.measured.size(); ++i) y[i] = x[st.measured[i]];
    } else {
      for (std::size_t i = 0; i < xm.size(); ++i) {
        const int f = st.meas_x_from[i];
        xm[i] = f >= 0 ? x[f] : f <= -2 ? plant_param_now(-(f + 2)) : 0.0;
      }
      for (std::size_t j = 0; j < st.meas_u_from.size(); ++j)
        um[j] = st.meas_u_from[j] >= 0 ? u_applied[st.meas_u_from[j]] : 0.0;
      for (std::size_t j = 0; j < st.meas_p_from.size(); ++j)
        pm[j] = st.meas_p_from[j] >= 0 ? plant_param_now(st.meas_p_from[j]) : 0.0;
      double* out = y.data();
      for (const OutputFn& o : st.meas_outputs) {
        o.f(xm.data(), um.data(), pm.data(), out);
        out += o.ny;
      }
    }
    sens_noise.add_to(y.data());
  };

  // Initial guesses: the controller's plan at the initial estimate and control; the
  // estimator's window at its initial guess, its references at the first measurement.
  std::vector<double> latest_est = estimate;
  if (!est) latest_est.assign(sc.x0.begin(), sc.x0.end());
  if (ctrl) {
    for (std::size_t i = 0; i < x0c.size(); ++i) x0c[i] = latest_est[st.ctrl_x_from[i]];
    if (ci->set_state_guess) ci->set_state_guess(ctrl->get(), -1, x0c.data());
    if (st.ctrl_extras.set_control_guess) {
      std::vector<double> g(st.ctrl_extras.nv, 0.0);
      for (int j = 0; j < nu; ++j)
        if (st.plant_u_from[j] >= 0 && st.plant_u_from[j] < st.ctrl_extras.nv) g[st.plant_u_from[j]] = u_prev[j];
      st.ctrl_extras.set_control_guess(ctrl->get(), -1, g.data());
    }
  }
  if (est) {
    if (ei->set_state_guess && !sc.xhat0.empty()) ei->set_state_guess(est->get(), -1, sc.xhat0.data());
    for (std::size_t j = 0; j < st.est_u_from.size(); ++j)
      ue[j] = st.est_u_from[j] >= 0 ? u_prev[st.est_u_from[j]] : 0.0;
    if (ei->set_reference && ei->nyN > 0 && ei->ny >= ei->nyN) {
      // stage residual [measurement; measured controls (positional); the rest 0]
      measure(plant.x(), u_prev);
      std::vector<double> r(ei->ny, 0.0);
      for (int i = 0; i < ei->nyN; ++i) r[i] = y[i];
      for (int i = ei->nyN, j = 0; i < ei->ny && j < static_cast<int>(ue.size()); ++i, ++j) r[i] = ue[j];
      for (int k = 0; k < ei->N; ++k) ei->set_reference(est->get(), k, r.data());
      // the terminal one too: the first preparation linearises the newest measurement there
      ei->set_reference(est->get(), ei->N, y.data());
    }
  }

  // Obstacles, on the fine plant trajectory (every substep).
  log.obstacle_clearance.assign(sc.obstacles.size(), std::nan(""));
  plant.observer = [&](const double* z, double where) {
    for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
      const Obstacle& ob = sc.obstacles[o];
      const double w = ob.over == "t" ? plant.time() : where;
      if (w < ob.from || w > ob.to) continue;
      const double v = z[st.obstacle_state[o]];
      double c = std::numeric_limits<double>::infinity();
      if (ob.lower) c = std::min(c, v - *ob.lower);
      if (ob.upper) c = std::min(c, *ob.upper - v);
      double& mc = log.obstacle_clearance[o];
      if (std::isnan(mc) || c < mc) mc = c;
    }
  };
  // An integer control: the plan rounded after feedback, its value applied (and the
  // per-value output checked on every substep, with the plant's control and parameters).
  IntegerRounding rounding(sc, st, ci ? ci->N : 0, log.control_names);
  std::vector<double> up(std::max(nu, 1), 0.0);
  auto plant_p = [&]() {
    const std::vector<double>& p = plant.params();
    return p.empty() ? up.data() : p.data();  // (any pointer for np = 0)
  };
  if (rounding.active()) {
    auto obstacles = plant.observer;
    plant.observer = [&, obstacles](const double* z, double where) {
      obstacles(z, where);
      rounding.observe(z, up.data(), plant_p());
    };
  }
  std::vector<double> plo(ci ? std::max(ci->np, 1) : 0), clo, chi;
  FaultInjector faults(sc.faults, st.fault_entry);

  // An unusable estimate (usable_estimate): the previous one, propagated over the sample
  // by the estimator's model with the control applied then (u_prev), at the plant's
  // parameters (e.g. the road's curvature); held when the estimator's model is not
  // registered.
  std::unique_ptr<Plant> est_plant;
  std::vector<double> pe_now, ue_model;
  if (est && st.est_model) {
    est_plant = std::make_unique<Plant>(*st.est_model, sc.substeps);
    pe_now.assign(std::max(st.est_model->np, 1), 0.0);
    ue_model.assign(std::max(st.est_model->nu, 1), 0.0);
  }
  auto propagate = [&](std::vector<double>& xe) {
    if (!est_plant) return;
    const rtigen_model_interface& em = *st.est_model;
    for (int i = 0; i < em.np; ++i)
      pe_now[i] = st.est_p_plant[i] >= 0 ? plant_param_now(st.est_p_plant[i]) : 0.0;
    for (int j = 0; j < em.nu; ++j)
      ue_model[j] = j < static_cast<int>(st.est_u_from.size()) && st.est_u_from[j] >= 0
                        ? u_prev[st.est_u_from[j]] : 0.0;
    est_plant->set_params(pe_now);
    est_plant->reset(xe, 0.0, 0.0);
    est_plant->step(ue_model.data(), sc.sample_time);
    if (est_plant->finite()) xe = est_plant->state();
  };

  const double Ts = sc.sample_time;
  const Clock::time_point start = Clock::now();
  for (long k = 0; k < N; ++k) {
    std::array<std::int64_t, kPhaseCount> ns{};
    Clock::time_point t0;
    if (opt.paced)  // a sample that overran its tick starts at once (no catching up)
      std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(k * Ts)));
    int est_prep = 0, ctrl_prep = 0;
    bool faulted = false;
    const double s_now = plant.independent();
    // Per-stage data before the preparation phases: parameters (map preview at each
    // stage's position, the estimate for params_from_estimate) and constraint bounds
    // (obstacles on the stages whose interval meets them).
    if (ctrl && ci->np > 0 && ci->set_params) {
      const double ds = ci->horizon / ci->N;
      for (int q = 0; q <= ci->N; ++q) {
        for (int i = 0; i < ci->np; ++i) {
          const int fe = st.ctrl_p_from_est[i], fp = st.ctrl_p_plant[i];
          plo[i] = fe >= 0 ? latest_est[fe] : fp >= 0 ? plant_param_at(fp, s_now + q * ds) : st.ctrl_params[i];
        }
        ci->set_params(ctrl->get(), q, plo.data());
      }
    }
    if (ctrl && ci->nh > 0 && ci->set_constraint_bounds && !sc.constraint_lower.empty()) {
      const double ds = ci->horizon / ci->N;
      for (int q = 0; q < ci->N; ++q) {
        clo = sc.constraint_lower;
        chi = sc.constraint_upper;
        const double a = s_now + q * ds, b = s_now + (q + 1) * ds;
        for (const Obstacle& ob : sc.obstacles) {
          if (ob.constraint < 0 || ob.over != indep || ob.to < a || ob.from > b) continue;
          if (ob.lower) clo[ob.constraint] = std::max(clo[ob.constraint], *ob.lower);
          if (ob.upper) chi[ob.constraint] = std::min(chi[ob.constraint], *ob.upper);
        }
        ci->set_constraint_bounds(ctrl->get(), q, clo.data(), chi.data());
      }
    }
    if (est && ei->np > 0 && ei->set_params) {
      const double ds = ei->horizon / ei->N;
      std::vector<double> pe(ei->np, 0.0);
      for (int q = 0; q <= ei->N; ++q) {
        for (int i = 0; i < ei->np; ++i)
          pe[i] = st.est_p_plant[i] >= 0 ? plant_param_at(st.est_p_plant[i], s_now - (ei->N - q) * ds) : 0.0;
        ei->set_params(est->get(), q, pe.data());
      }
    }
    if (est) {
      t0 = Clock::now();
      est_prep = est->itf().prepare(est->get());
      ns[kEstPrepare] = since(t0);
      log.est_prepare_names.push_back(est->status(est_prep));
    }
    if (ctrl) {
      t0 = Clock::now();
      ctrl_prep = ci->prepare(ctrl->get());
      ns[kCtrlPrepare] = since(t0);
      log.ctrl_prepare_names.push_back(ctrl->status(ctrl_prep));
    }
    // The measurement arrives (or, dropped, the input buffer holds the last one; the
    // noise is drawn either way, so a dropout does not shift the noise sequences).
    const double* x = plant.x();
    const bool lost = dropout.next() && k > 0;
    if (sc.dropout > 0) log.dropped.push_back(lost ? 1 : 0);
    if (est) {
      measure(x, u_prev);
      if (lost) y = y_held;
      y_held = y;
      for (std::size_t j = 0; j < st.est_u_from.size(); ++j)
        ue[j] = st.est_u_from[j] >= 0 ? u_prev[st.est_u_from[j]] : 0.0;
      bool hit = faults.apply("measurement", k, y.data(), y.size());
      hit = faults.apply("u_applied", k, ue.data(), ue.size()) || hit;
      faulted = faulted || hit;
      t0 = Clock::now();
      int rc = ei->feedback(est->get(), y.data(), ue.data(), estimate.data());
      ns[kEstFeedback] = since(t0);
      log.est.push_back(est->stats(rc));
      log.est.back().prepare_status = est_prep;
      log.est_status_names.push_back(est->status(rc));
      const bool good = usable_estimate(*est, rc) && all_finite(estimate);
      if (!good) {
        if (k > 0) propagate(latest_est);  // from the previous sample's estimate
        estimate = latest_est;
        ++log.propagated;
      }
      log.est_propagated.push_back(good ? 0 : 1);
      latest_est = estimate;
    } else {
      for (int i = 0; i < nx; ++i) estimate[i] = x[i];
      sens_noise.add_to(estimate.data());
      if (lost) estimate = estimate_held;
      estimate_held = estimate;
      faulted = faults.apply("measurement", k, estimate.data(), estimate.size()) || faulted;
    }
    if (ctrl) {
      for (std::size_t i = 0; i < x0c.size(); ++i) x0c[i] = estimate[st.ctrl_x_from[i]];
      faulted = faults.apply("x0", k, x0c.data(), x0c.size()) || faulted;
      t0 = Clock::now();
      int rc = ci->feedback(ctrl->get(), x0c.data(), uc.data(), uc.data());  // u_applied: unused by an NMPC
      ns[kCtrlFeedback] = since(t0);
      log.ctrl.push_back(ctrl->stats(rc));
      log.ctrl.back().prepare_status = ctrl_prep;
      log.ctrl_status_names.push_back(ctrl->status(rc));
      log.ctrl_fallback.push_back(usable(*ctrl, rc) ? 0 : 1);
      log.fallback_controls += log.ctrl_fallback.back();
      if (rounding.active()) rounding.round(ctrl->get(), uc.data());
      for (int j = 0; j < nu; ++j) u[j] = uc[st.plant_u_from[j]];
      double sl = std::nan("");
      if (st.ctrl_extras.get_control && st.ctrl_extras.nv > ci->nu) {
        const double* u0 = st.ctrl_extras.get_control(ctrl->get(), 0);
        sl = 0.0;
        for (int j = ci->nu; j < st.ctrl_extras.nv; ++j) sl = std::max(sl, u0[j]);
      }
      log.slack.push_back(sl);
    } else {
      u = u_prev;
    }
    if (!all_finite(u)) {
      u = u_prev;
      ++log.held;
    }
    ua = u;
    act_noise.add_to(ua.data());

    log.faulted.push_back(faulted ? 1 : 0);
    log.faulted_samples += faulted ? 1 : 0;
    log.t.push_back(k * Ts);  // exact, not a running sum
    log.independent.push_back(plant.independent());
    log.x.insert(log.x.end(), x, x + nx);
    log.u.insert(log.u.end(), u.begin(), u.end());
    log.u_applied.insert(log.u_applied.end(), ua.begin(), ua.end());
    if (est) log.xhat.insert(log.xhat.end(), estimate.begin(), estimate.end());
    for (int f : st.est_truth)
      log.truth.push_back(f >= 0 ? x[f] : f <= -2 ? plant_param_now(-(f + 2)) : std::nan(""));

    std::copy(ua.begin(), ua.end(), up.begin());
    rounding.sample(x, up.data(), plant_p());
    t0 = Clock::now();
    plant.step(ua.data(), Ts);
    ns[kPlant] = since(t0);

    if (est) {
      t0 = Clock::now();
      ei->shift(est->get());
      // the solver's shift alone (its arrival-cost update): the guesses below are the
      // simulator's, on the host
      ns[kEstShift] = since(t0);
      // The new last interval will be driven by the control just applied: start its
      // linearisation there (the shift copied the previous interval's), so the feedback's
      // single Gauss-Newton step does not have to bridge a step in the inputs.
      if (st.est_extras.set_control_guess && st.est_extras.get_control) {
        std::vector<double> g(st.est_extras.get_control(est->get(), ei->N - 1),
                              st.est_extras.get_control(est->get(), ei->N - 1) + st.est_extras.nv);
        for (std::size_t j = 0; j < st.est_u_from.size() && j < g.size(); ++j)
          if (st.est_u_from[j] >= 0) g[j] = u[st.est_u_from[j]];
        st.est_extras.set_control_guess(est->get(), ei->N - 1, g.data());
        // ... and its end state, the newest node, at the model's prediction from the
        // previous node with that control (the shift left the previous node's state
        // there, 1 interval behind: its outputs would be linearised at the old steering
        // angle and slips)
        if (st.est_model && ei->get_state && ei->set_state_guess) {
          const rtigen_model_interface& em = *st.est_model;
          const double* xo = ei->get_state(est->get(), ei->N - 1);
          std::vector<double> xg(xo, xo + em.nx), pe(std::max(em.np, 1), 0.0);
          for (int i = 0; i < em.np; ++i)
            pe[i] = st.est_p_plant[i] >= 0 ? plant_param_at(st.est_p_plant[i], plant.independent()) : 0.0;
          g.resize(std::max<std::size_t>(g.size(), em.nu), 0.0);
          for (int j = 0; j < em.nu; ++j)
            if (j >= static_cast<int>(st.est_u_from.size()) || st.est_u_from[j] < 0) g[j] = 0.0;
          Rk4 rk(em.nx);
          auto f = [&](double, const double* z, double* zd) { em.f(z, g.data(), pe.data(), zd); };
          const int steps = 20;
          const double h = ei->horizon / ei->N / steps;
          for (int q = 0; q < steps; ++q) rk.step(f, q * h, xg.data(), h);
          if (all_finite(xg)) ei->set_state_guess(est->get(), ei->N, xg.data());
        }
      }
    }
    if (ctrl) {
      t0 = Clock::now();
      ci->shift(ctrl->get());
      ns[kCtrlShift] = since(t0);
      set_references(ci->N - 1);  // the new last stage (and the terminal one)
    }
    for (int p = 0; p < kPhaseCount; ++p) log.ns[p].push_back(ns[p]);
    u_prev = u;
    log.samples = k + 1;
    if (!plant.finite()) {
      log.aborted = true;
      log.abort_reason = "the plant state is not finite after sample " + std::to_string(k);
      break;
    }
    if (opt.progress && !opt.progress(k + 1, N, log.spatial ? plant.independent() : plant.time())) {
      log.stopped = true;
      break;
    }
  }
  log.integer = std::move(rounding.log);
  log.final_x = plant.state();
  log.final_t = log.samples * Ts;
  log.final_independent = plant.independent();
  return log;
}

}  // namespace rtigen::sim
