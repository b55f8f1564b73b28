#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "timing_stats.hpp"

namespace rtigen::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double a) {
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  return w <= -kPi ? w + 2.0 * kPi : w;
}

nlohmann::ordered_json named(const std::vector<std::string>& names, const double* v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = v[i];
  return j;
}

// max(0, lo - v, v - hi) over a flat log of rows of n values.
double max_violation(const std::vector<double>& rows, std::size_t n,
                     const std::vector<double>& lo, const std::vector<double>& hi) {
  double worst = 0.0;
  if (lo.empty()) return worst;
  for (std::size_t r = 0; r * n < rows.size(); ++r)
    for (std::size_t i = 0; i < n; ++i) {
      double v = rows[r * n + i];
      worst = std::max({worst, lo[i] - v, v - hi[i]});
    }
  return worst;
}

}  // namespace

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

using json = nlohmann::ordered_json;

std::vector<double> state_error(const double* x, const std::vector<double>& target,
                                const std::vector<int>& wrap) {
  std::vector<double> e(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) e[i] = x[i] - target[i];
  for (int i : wrap) e[i] = wrap_angle(e[i]);
  for (double& v : e) v = std::abs(v);
  return e;
}

Evaluation evaluate(const Scenario& sc, const Setup& st, const RunOptions& opt,
                    const RunLog& log) {
  Evaluation ev;
  nlohmann::ordered_json& j = ev.summary;
  const std::size_t nx = log.nx, nu = log.nu;
  j["scenario"] = sc.name;
  j["file"] = sc.file;
  j["model"] = sc.model;
  j["controller"] = sc.controller;
  j["estimator"] = sc.estimator.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(sc.estimator);
  j["seed"] = opt.seed;
  j["overrides"] = sc.overrides;
  j["timing_recorded"] = opt.timing;
  if (opt.timing) {  // how it ran, not what: left out with the timing (--no-timing)
    j["threads"] = opt.threads;
    const char* policy = std::getenv("OMP_WAIT_POLICY");  // read by the OpenMP runtime at start
    j["omp_wait_policy"] = policy ? policy : "";
  }
  j["paced"] = opt.paced;
  if (sc.max_qp_iterations > 0) j["max_qp_iterations"] = sc.max_qp_iterations;
  j["sample_time"] = sc.sample_time;
  j["substeps"] = sc.substeps;
  j["samples_requested"] = opt.samples;
  j["samples"] = log.samples;
  j["completed"] = !log.aborted;
  if (log.aborted) j["abort_reason"] = log.abort_reason;
  j["final_time"] = log.final_t;
  if (log.spatial) j["final_independent"] = log.final_independent;
  j["final_state"] = named(log.state_names, log.final_x.data());
  j["held_controls"] = log.held;
  if (sc.dropout > 0) {
    long lost = 0;
    for (int d : log.dropped) lost += d;
    j["dropout"] = sc.dropout;
    j["dropped_measurements"] = lost;
  }

  // Bounds (of the commanded controls, and of the true states).
  const double uviol = max_violation(log.u, nu, sc.u_lower, sc.u_upper);
  j["max_control_bound_violation"] = sc.u_lower.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(uviol);
  std::vector<double> xs = log.x;
  xs.insert(xs.end(), log.final_x.begin(), log.final_x.end());
  const double xviol = max_violation(xs, nx, sc.x_lower, sc.x_upper);
  j["max_state_bound_violation"] = sc.x_lower.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(xviol);

  // Timing.
  nlohmann::ordered_json timing = nlohmann::ordered_json::object();
  for (int p = 0; p < kPhaseCount; ++p) {
    bool used = (p == kPlant) || ((p == kEstPrepare || p == kEstFeedback || p == kEstShift)
                                      ? st.estimator != nullptr : st.controller != nullptr);
    if (!used) continue;
    TimingStats t = timing_stats(log.ns[p]);
    timing[phase_name(p)] = {{"median", t.median_us}, {"p99", t.p99_us}, {"max", t.max_us},
                             {"mean", t.mean_us}, {"count", t.count}};
  }
  if (opt.timing) j["timing_us"] = timing;

  // Status counts (by the solver's own status strings, and the QP's status codes).
  auto counts = [](const std::vector<std::string>& prep, const std::vector<std::string>& names,
                   const std::vector<SolverCall>& calls) {
    json c;
    std::map<std::string, long> by_prep, by_name, by_qp;
    for (const std::string& s : prep) ++by_prep[s];
    long iters = 0, max_iters = 0;
    for (const std::string& s : names) ++by_name[s];
    for (const SolverCall& call : calls) {
      ++by_qp[std::to_string(call.qp_status)];
      iters += call.qp_iterations;
      max_iters = std::max<long>(max_iters, call.qp_iterations);
    }
    // every status other than code 0 (SOLVED), by name: prepare's and feedback's
    std::map<std::string, long> prep_bad, bad;
    long bad_total = 0;
    for (std::size_t k = 0; k < calls.size(); ++k) {
      if (calls[k].prepare_status != 0 && k < prep.size()) ++prep_bad[prep[k]];
      if (calls[k].status != 0 && k < names.size()) ++bad[names[k]], ++bad_total;
    }
    c["prepare_status"] = by_prep;
    c["status"] = by_name;
    c["not_solved"] = bad;
    c["not_solved_total"] = bad_total;
    c["prepare_not_solved"] = prep_bad;
    c["qp_status"] = by_qp;
    c["qp_iterations_total"] = iters;
    c["qp_iterations_max"] = max_iters;
    return c;
  };
  nlohmann::ordered_json status = nlohmann::ordered_json::object();
  if (st.controller) status["controller"] = counts(log.ctrl_prepare_names, log.ctrl_status_names, log.ctrl);
  if (st.estimator) status["estimator"] = counts(log.est_prepare_names, log.est_status_names, log.est);
  j["status_counts"] = status;
  // what the loop did about failures (closed_loop.hpp), and the faults injected
  if (st.estimator) j["propagated_estimates"] = log.propagated;
  if (st.estimator) {  // samples whose measurement the estimator refused, wholly or in part
    long refused = 0;
    for (const std::string& n : log.est_status_names) refused += n == "implausible_input" || n == "nan_input";
    j["refused_samples"] = refused;
  }
  if (st.controller) j["fallback_controls"] = log.fallback_controls;
  if (!sc.faults.empty()) {
    json faults = json::array();
    for (std::size_t q = 0; q < sc.faults.size(); ++q) {
      const Fault& f = sc.faults[q];
      faults.push_back({{"kind", f.kind}, {"channel", f.channel},
                        {"entry", q < st.fault_entry_name.size() ? json(st.fault_entry_name[q]) : json()},
                        {"value", f.kind == "value" || f.kind == "offset" ? json(f.value) : json()},
                        {"start", f.start}, {"samples", f.samples}});
    }
    j["faults"] = faults;
    j["faulted_samples"] = log.faulted_samples;
  }

  // Criteria.
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  ev.criteria.push_back({"completed", !log.aborted,
                         log.aborted ? log.abort_reason : std::to_string(log.samples) + " samples"});
  const SuccessCriteria& sx = sc.success;
  if (!sx.target.empty()) {
    auto e = state_error(log.final_x.data(), sx.target, st.wrap);
    bool ok = true;
    std::string worst;
    for (std::size_t i = 0; i < nx; ++i)
      if (!(e[i] <= sx.tolerance[i])) {
        ok = false;
        worst += (worst.empty() ? "" : ", ") + log.state_names[i] + " " + fmt(e[i]) + " > " +
                 fmt(sx.tolerance[i]);
      }
    metrics["final_state_error"] = {{"error", named(log.state_names, e.data())},
                                    {"tolerance", named(log.state_names, sx.tolerance.data())},
                                    {"ok", ok}};
    ev.criteria.push_back({"final_state_error", ok, ok ? "within tolerance" : worst});
    if (sx.after) {
      std::vector<double> worst_e(nx, 0.0);
      long counted = 0;
      auto take = [&](const double* x) {
        auto ek = state_error(x, sx.target, st.wrap);
        for (std::size_t i = 0; i < nx; ++i) worst_e[i] = std::max(worst_e[i], ek[i]);
        ++counted;
      };
      for (long k = 0; k < log.samples; ++k)
        if (log.t[k] >= *sx.after - 1e-12) take(&log.x[k * nx]);
      if (log.final_t >= *sx.after - 1e-12) take(log.final_x.data());
      bool ok2 = counted > 0;
      std::string bad = counted ? "" : "no sample after t = " + fmt(*sx.after);
      for (std::size_t i = 0; i < nx && counted; ++i)
        if (!(worst_e[i] <= sx.tolerance[i])) {
          ok2 = false;
          bad += (bad.empty() ? "" : ", ") + log.state_names[i] + " " + fmt(worst_e[i]) + " > " +
                 fmt(sx.tolerance[i]);
        }
      metrics["max_error_after"] = {{"after", *sx.after},
                                    {"error", named(log.state_names, worst_e.data())},
                                    {"samples", counted},
                                    {"ok", ok2}};
      ev.criteria.push_back({"max_error_after", ok2,
                             ok2 ? "within tolerance for t >= " + fmt(*sx.after) : bad});
    }
  }
  if (!sc.u_lower.empty() || sx.max_control_violation) {
    double limit = sx.max_control_violation.value_or(1e-9);
    bool ok = uviol <= limit;
    metrics["max_control_violation"] = {{"value", uviol}, {"limit", limit}, {"ok", ok}};
    ev.criteria.push_back({"max_control_violation", ok, fmt(uviol) + (ok ? " <= " : " > ") + fmt(limit)});
  }
  if (sx.max_state_violation) {
    bool ok = xviol <= *sx.max_state_violation;
    metrics["max_state_violation"] = {{"value", xviol}, {"limit", *sx.max_state_violation}, {"ok", ok}};
    ev.criteria.push_back({"max_state_violation", ok,
                           fmt(xviol) + (ok ? " <= " : " > ") + fmt(*sx.max_state_violation)});
  }
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
    const Obstacle& ob = sc.obstacles[o];
    const int i = st.obstacle_state[o];
    double margin = std::numeric_limits<double>::infinity();
    long inside = 0;
    for (long k = 0; k <= log.samples; ++k) {
      const double* x = k < log.samples ? &log.x[k * nx] : log.final_x.data();
      double w = ob.over == "t" ? (k < log.samples ? log.t[k] : log.final_t)
                                : (k < log.samples ? log.independent[k] : log.final_independent);
      if (w < ob.from || w > ob.to) continue;
      ++inside;
      if (ob.lower) margin = std::min(margin, x[i] - *ob.lower);
      if (ob.upper) margin = std::min(margin, *ob.upper - x[i]);
    }
    // the fine trajectory (every plant substep) when recorded
    if (o < log.obstacle_clearance.size() && !std::isnan(log.obstacle_clearance[o])) {
      margin = std::min(margin, log.obstacle_clearance[o]);
      inside = std::max<long>(inside, 1);
    }
    bool reached = inside > 0;
    bool ok = reached && margin >= 0.0;
    obstacles.push_back({{"name", ob.name}, {"from", ob.from}, {"to", ob.to},
                         {"extent", ob.extent.empty() ? json() : json(ob.extent)},
                         {"lower", ob.lower ? json(*ob.lower) : json()},
                         {"upper", ob.upper ? json(*ob.upper) : json()},
                         {"samples_inside", inside},
                         {"margin", reached ? nlohmann::ordered_json(margin) : nlohmann::ordered_json()},
                         {"ok", ok}});
    if (sx.obstacles)
      ev.criteria.push_back({"obstacle '" + ob.name + "'", ok,
                             reached ? "margin " + fmt(margin) : "never reached"});
  }
  if (!sc.obstacles.empty()) metrics["obstacles"] = obstacles;
  if (st.reach_state >= 0) {  // the first sample within the tolerance of the value
    double at = std::nan("");
    for (long k = 0; k <= log.samples && std::isnan(at); ++k) {
      const double* x = k < log.samples ? &log.x[k * nx] : log.final_x.data();
      if (std::abs(x[st.reach_state] - sx.reach_value) <= sx.reach_tolerance)
        at = k < log.samples ? log.t[k] : log.final_t;
    }
    const bool ok = !std::isnan(at) && (!sx.reach_within || at <= *sx.reach_within);
    metrics["reach"] = {{"state", sx.reach_state}, {"value", sx.reach_value},
                        {"tolerance", sx.reach_tolerance}, {"time", std::isnan(at) ? json() : json(at)},
                        {"within", sx.reach_within ? json(*sx.reach_within) : json()}, {"ok", ok}};
    ev.criteria.push_back({"reach", ok, std::isnan(at) ? sx.reach_state + " never within " + fmt(sx.reach_tolerance) +
                                                             " of " + fmt(sx.reach_value)
                                                       : "at t = " + fmt(at)});
  }
  j["metrics"] = metrics;
  evaluate_integer(sc, log, j, ev.criteria);

  // The obstacle scenario's figures (issue 6): clearances, slack, estimation, timing.
  if (!sc.obstacles.empty()) {
    bool collision = false;
    json clear = json::array(), names = json::array();
    for (const auto& o : obstacles) {
      clear.push_back(o["margin"]);
      names.push_back(o["name"]);
      if (!o["ok"].get<bool>()) collision = true;
    }
    j["collision"] = collision;
    j["min_clearance_m"] = clear;
    j["obstacle_names"] = names;
  }
  {
    double ms = -1;
    for (double v : log.slack)
      if (!std::isnan(v)) ms = std::max(ms, v);
    j["max_slack_m"] = ms >= 0 ? json(ms) : json();
  }
  if (log.nxhat > 0 && !log.truth.empty()) {
    const std::size_t ne = static_cast<std::size_t>(log.nxhat);
    const long skip = st.estimator ? st.estimator->N : 0;  // the first window fills
    auto err = [&](long k, std::size_t i) { return log.xhat[k * ne + i] - log.truth[k * ne + i]; };
    json groups = json::object();
    for (std::size_t g = 0; g < sc.estimate_groups.size(); ++g) {
      json per = json::object();
      double sum = 0;
      long n = 0;
      for (int i : st.group_index[g]) {
        double si = 0;
        long ni = 0;
        for (long k = skip; k < log.samples; ++k) {
          double e = err(k, i);
          if (std::isfinite(e)) si += e * e, ++ni;
        }
        per[log.estimate_names[i]] = ni ? json(std::sqrt(si / ni)) : json();
        sum += si, n += ni;
      }
      groups[sc.estimate_groups[g].name] = {{"rms", n ? json(std::sqrt(sum / n)) : json()},
                                            {"states", per}};
    }
    j["rms_estimation_error"] = groups;
    // Profiled parameters that are estimated: error before / after each jump, and the
    // distance (or time) from the jump until the estimate is within settle_tolerance.
    json est = json::array();
    json settle_first;
    for (std::size_t q = 0; q < sc.param_profiles.size(); ++q) {
      const ParamProfile& pr = sc.param_profiles[q];
      auto it = std::find(log.estimate_names.begin(), log.estimate_names.end(), pr.name);
      if (it == log.estimate_names.end()) continue;
      const std::size_t i = static_cast<std::size_t>(it - log.estimate_names.begin());
      auto where = [&](long k) { return pr.over == "t" ? log.t[k] : log.independent[k]; };
      const double tol = sx.settle_tolerance;
      json segs = json::array();
      for (std::size_t b = 0; b < pr.at.size(); ++b) {
        const double from = pr.at[b], to = b + 1 < pr.at.size() ? pr.at[b + 1] : 1e300;
        double first = -1, stays = -1, se = 0, me = 0, settled_se = 0;
        long n = 0, ns = 0;
        for (long k = skip; k < log.samples; ++k) {
          const double w = where(k);
          if (w < from || w >= to) continue;
          const double e = err(k, i);
          se += e * e, me = std::max(me, std::fabs(e)), ++n;
          if (first < 0 && std::fabs(e) <= tol) first = w - from;
          if (std::fabs(e) > tol) stays = -1;
          else if (stays < 0) stays = w - from;
        }
        for (long k = skip; k < log.samples && first >= 0; ++k) {
          const double w = where(k);
          if (w < from + first || w >= to) continue;
          settled_se += err(k, i) * err(k, i), ++ns;
        }
        json seg = {{"from", from}, {"true_value", pr.value[b]}, {"samples", n},
                    {"rms_error", n ? json(std::sqrt(se / n)) : json()},
                    {"max_abs_error", n ? json(me) : json()},
                    {"settle_distance", first >= 0 ? json(first) : json()},
                    {"settled_for_good_after", stays >= 0 ? json(stays) : json()},
                    {"rms_error_after_settling", ns ? json(std::sqrt(settled_se / ns)) : json()}};
        segs.push_back(seg);
        if (b >= 1 && settle_first.is_null() && first >= 0) settle_first = first;
        if (b >= 1 && sx.max_settle_distance) {
          bool ok = first >= 0 && first <= *sx.max_settle_distance;
          ev.criteria.push_back({pr.name + " settles after the jump at " + fmt(from), ok,
                                 first >= 0 ? "within " + fmt(tol) + " after " + fmt(first) + " (limit " +
                                                  fmt(*sx.max_settle_distance) + ")"
                                            : "never within " + fmt(tol)});
        }
      }
      est.push_back({{"name", pr.name}, {"over", pr.over}, {"tolerance", tol}, {"segments", segs}});
    }
    j["estimation"] = est;
    j["mu_settle_distance_m"] = settle_first;
  }
  if (opt.timing) {
    // Table 3 of the paper (ms), beside ours (us).
    json t3 = json::object();
    auto put = [&](const char* key, int phase) {
      if (log.ns[phase].empty() || (phase <= kEstShift && !st.estimator) ||
          (phase >= kCtrlPrepare && phase <= kCtrlShift && !st.controller))
        return;
      const TimingStats t = timing_stats(log.ns[phase]);
      t3[key] = {{"median", t.median_us}, {"p99", t.p99_us}, {"max", t.max_us}};
    };
    put("nmpc_prepare_us", kCtrlPrepare);
    put("nmpc_feedback_us", kCtrlFeedback);
    put("mhe_prepare_us", kEstPrepare);
    put("mhe_feedback_us", kEstFeedback);
    // not in the paper's table, but every sample's: the NMPC's shift of its plan, the
    // MHE's arrival-cost update
    put("nmpc_shift_us", kCtrlShift);
    put("mhe_shift_us", kEstShift);
    j["timing"] = t3;
    j["timing_paper_ms"] = {{"nmpc_prepare", 5.8}, {"nmpc_feedback", 15.2},
                            {"mhe_prepare", 5.0}, {"mhe_feedback", 16.6},
                            {"source", "Zanon et al. 2014, Table 3 (likely reading, VEHICLE.md); 2.8 GHz Intel i7 mobile"}};
  }

  ev.success = true;
  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  for (const Criterion& c : ev.criteria)
    if (!c.ok) {
      ev.success = false;
      failed.push_back(c.name + ": " + c.detail);
    }
  j["failed_criteria"] = failed;
  j["success"] = ev.success;
  return ev;
}

void write_csv(const RunLog& log, const std::string& path, bool timing) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out.precision(12);
  out << "t";
  if (log.spatial) out << ",independent";
  for (const auto& n : log.state_names) out << ",x_" << n;
  for (const auto& n : log.control_names) out << ",u_" << n;
  for (const auto& n : log.control_names) out << ",ua_" << n;
  for (const auto& n : log.estimate_names)
    if (log.nxhat) out << ",xhat_" << n;
  // the true value of estimates that are plant parameters (e.g. friction), and the slack
  std::vector<std::size_t> truth_cols;
  for (std::size_t i = 0; log.nxhat && i < log.estimate_names.size(); ++i) {
    bool is_state = std::find(log.state_names.begin(), log.state_names.end(), log.estimate_names[i]) != log.state_names.end();
    if (!is_state && log.truth.size() == log.xhat.size() && !log.truth.empty() && !std::isnan(log.truth[i])) {
      truth_cols.push_back(i);
      out << ",true_" << log.estimate_names[i];
    }
  }
  const bool has_slack = !log.slack.empty() && !std::isnan(log.slack[0]);
  if (has_slack) out << ",ctrl_slack";
  const bool has_dropped = !log.dropped.empty();
  if (has_dropped) out << ",dropped";
  const bool has_c = !log.ctrl.empty(), has_e = !log.est.empty();
  const bool has_fault = std::find(log.faulted.begin(), log.faulted.end(), 1) != log.faulted.end();
  if (has_fault) out << ",fault";
  integer_csv_header(log.integer, out);
  if (has_c) out << ",ctrl_prepare_status,ctrl_status,ctrl_qp_status,ctrl_qp_iter,ctrl_kkt,ctrl_fallback";
  if (has_e) out << ",est_prepare_status,est_status,est_qp_status,est_qp_iter,est_kkt,est_propagated";
  for (int p = 0; p < kPhaseCount && timing; ++p) {
    bool est_phase = p == kEstPrepare || p == kEstFeedback || p == kEstShift;
    bool ctrl_phase = p == kCtrlPrepare || p == kCtrlFeedback || p == kCtrlShift;
    if ((est_phase && !has_e) || (ctrl_phase && !has_c)) continue;
    out << "," << phase_name(p) << "_us";
  }
  out << "\n";
  for (long k = 0; k < log.samples; ++k) {
    out << log.t[k];
    if (log.spatial) out << "," << log.independent[k];
    for (int i = 0; i < log.nx; ++i) out << "," << log.x[k * log.nx + i];
    for (int i = 0; i < log.nu; ++i) out << "," << log.u[k * log.nu + i];
    for (int i = 0; i < log.nu; ++i) out << "," << log.u_applied[k * log.nu + i];
    for (int i = 0; i < log.nxhat; ++i) out << "," << log.xhat[k * log.nxhat + i];
    for (std::size_t i : truth_cols) out << "," << log.truth[k * log.nxhat + i];
    if (has_slack) out << "," << log.slack[k];
    if (has_dropped) out << "," << log.dropped[k];
    auto call = [&](const SolverCall& c) {
      out << "," << c.prepare_status << "," << c.status << "," << c.qp_status << "," << c.qp_iterations << "," << c.kkt;
    };
    if (has_fault) out << "," << log.faulted[k];
    integer_csv_row(log.integer, k, out);
    if (has_c) call(log.ctrl[k]), out << "," << log.ctrl_fallback[k];
    if (has_e) call(log.est[k]), out << "," << log.est_propagated[k];
    for (int p = 0; p < kPhaseCount && timing; ++p) {
      bool est_phase = p == kEstPrepare || p == kEstFeedback || p == kEstShift;
      bool ctrl_phase = p == kCtrlPrepare || p == kCtrlFeedback || p == kCtrlShift;
      if ((est_phase && !has_e) || (ctrl_phase && !has_c)) continue;
      out << "," << static_cast<double>(log.ns[p][k]) * 1e-3;
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_json(const nlohmann::ordered_json& j, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_text(const std::string& text, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace rtigen::sim
