#include "scenario_check.hpp"

#include <algorithm>

#include "faults.hpp"

namespace rtigen::sim {

namespace {

std::vector<std::string> names_of(const char* const* names, int n, const char* what) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i)
    out.push_back(names && names[i] ? names[i] : std::string(what) + std::to_string(i));
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

int index_of(const std::vector<std::string>& v, const std::string& name) {
  auto it = std::find(v.begin(), v.end(), name);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

[[noreturn]] void fail(const Scenario& sc, const std::string& key, const std::string& what) {
  throw ScenarioError(sc.where(key) + what);
}

void expect_size(const Scenario& sc, const std::string& key, const std::vector<double>& v,
                 std::size_t n, const std::string& of) {
  if (!v.empty() && v.size() != n)
    fail(sc, key, "has " + std::to_string(v.size()) + " values, expected " + std::to_string(n) +
                      " (" + of + ")");
}

struct Signals {
  std::vector<std::string> x, u, p;
  bool named = false;
};

Signals solver_signals(const rtigen_solver_interface& s, const Registry& reg) {
  Signals sig;
  if (const rtigen_model_interface* m = s.model ? reg.model(s.model) : nullptr;
      m && m->nx == s.nx && m->nu <= s.nu && m->np == s.np) {
    sig.x = names_of(m->state_names, m->nx, "x");
    sig.u = names_of(m->control_names, m->nu, "u");
    // the solver's own extra controls (e.g. an MHE's Huber split) after the model's
    for (int j = m->nu; j < s.nu; ++j) sig.u.push_back("(solver control " + std::to_string(j) + ")");
    sig.p = names_of(m->param_names, m->np, "p");
    sig.named = true;
  }
  return sig;
}

// to[i] = index in `from` of the entry of the same name (or -1 if `optional`); positional
// when either side has no names.
std::vector<int> map_signals(const Scenario& sc, const std::string& key, const Signals& to_sig,
                             const std::vector<std::string>& to, const std::vector<std::string>& from,
                             bool named, bool optional, const std::string& what) {
  std::vector<int> out(to.size(), -1);
  if (!named || !to_sig.named) {
    if (to.size() != from.size() && !optional)
      fail(sc, key, what + ": sizes differ (" + std::to_string(to.size()) + " vs " +
                        std::to_string(from.size()) + ") and the solver's model is not registered, "
                        "so they cannot be matched by name");
    for (std::size_t i = 0; i < to.size(); ++i)
      out[i] = i < from.size() ? static_cast<int>(i) : -1;
    return out;
  }
  for (std::size_t i = 0; i < to.size(); ++i) {
    out[i] = index_of(from, to[i]);
    if (out[i] < 0 && !optional)
      fail(sc, key, what + ": '" + to[i] + "' has no source (available: " + join(from) + ")");
  }
  return out;
}

}  // namespace

// [integer] and [success] reach_state: the names resolved, the sizes checked.
static void check_integer(const Scenario& sc, const Registry& reg, Setup& st) {
  const std::vector<std::string> xs = names_of(st.model->state_names, st.model->nx, "x");
  if (!sc.success.reach_state.empty()) {
    st.reach_state = index_of(xs, sc.success.reach_state);
    if (st.reach_state < 0)
      fail(sc, "success.reach_state", "'" + sc.success.reach_state + "' is not a state of the plant (states: " +
                                          join(xs) + ")");
  }
  if (sc.integer.output.empty()) return;
  const SolverExtras& e = st.ctrl_extras;
  if (!st.controller || !e.round_integer)
    fail(sc, "integer.output", "needs a controller with an integer control (control NAME in {lo..hi} convexify)");
  auto m = reg.outputs.find(sc.model);
  auto o = m == reg.outputs.end() ? decltype(m->second.end()){} : m->second.find(sc.integer.output);
  if (m == reg.outputs.end() || o == m->second.end())
    fail(sc, "integer.output", "'" + sc.integer.output + "' is not a registered output of '" + sc.model +
                                   "' (RTIGEN_SIM_OUTPUTS_" + sc.model + ")");
  if (o->second.ny != e.integer_count)
    fail(sc, "integer.output", "'" + sc.integer.output + "' has " + std::to_string(o->second.ny) +
                                   " entries, the integer control " + std::to_string(e.integer_count) + " values");
  st.integer_output = o->second;
}

Setup check_scenario(const Scenario& sc, const Registry& reg) {
  Setup st;
  st.model = reg.model(sc.model);
  if (!st.model)
    fail(sc, "scenario.model", "unknown model '" + sc.model + "' (known: " + reg.model_names() + ")");
  const rtigen_model_interface& m = *st.model;
  if (!m.f) fail(sc, "scenario.model", "the model '" + sc.model + "' has no right-hand side");
  const bool spatial = m.independent && std::string(m.independent) != "t";
  if (spatial && !m.rate)
    fail(sc, "scenario.model", "the spatial model '" + sc.model + "' has no rate function");
  const auto xs = names_of(m.state_names, m.nx, "x");
  const auto us = names_of(m.control_names, m.nu, "u");
  const auto ps = names_of(m.param_names, m.np, "p");
  const std::string indep = m.independent ? m.independent : "t";

  if (sc.controller != "none") {
    st.controller = reg.solver(sc.controller);
    if (!st.controller)
      fail(sc, "scenario.controller", "unknown controller '" + sc.controller + "' (known: none" +
                                          (reg.solvers.empty() ? "" : ", " + reg.solver_names()) + ")");
    if (st.controller->kind != RTIGEN_KIND_NMPC)
      fail(sc, "scenario.controller", "'" + sc.controller + "' is not an NMPC solver");
  }
  if (!sc.estimator.empty()) {
    st.estimator = reg.solver(sc.estimator);
    if (!st.estimator)
      fail(sc, "scenario.estimator", "unknown estimator '" + sc.estimator + "' (known: " +
                                         reg.solver_names() + ")");
    if (st.estimator->kind != RTIGEN_KIND_MHE)
      fail(sc, "scenario.estimator", "'" + sc.estimator + "' is not an MHE solver");
  }

  // Plant-side sizes.
  expect_size(sc, "initial.x", sc.x0, m.nx, "the states of '" + sc.model + "': " + join(xs));
  if (sc.x0.empty()) fail(sc, "initial.x", "must list the initial state");
  expect_size(sc, "initial.u", sc.u0, m.nu, "the controls of '" + sc.model + "': " + join(us));
  expect_size(sc, "noise.actuator_sigma", sc.actuator_sigma, m.nu, "one per control: " + join(us));
  expect_size(sc, "limits.u_lower", sc.u_lower, m.nu, "one per control: " + join(us));
  expect_size(sc, "limits.x_lower", sc.x_lower, m.nx, "one per state: " + join(xs));
  expect_size(sc, "success.target", sc.success.target, m.nx, "one per state: " + join(xs));
  if (!spatial && sc.independent0 != 0.0)
    fail(sc, "initial.independent", "only for spatial models ('" + sc.model + "' is a time model)");

  st.plant_params.assign(m.np, 0.0);
  for (const auto& [name, value] : sc.params) {
    int i = index_of(ps, name);
    if (i >= 0) st.plant_params[i] = value;
  }
  for (std::size_t q = 0; q < sc.param_profiles.size(); ++q) {  // keys as the loader's: "param_profile 0.name"
    const ParamProfile& p = sc.param_profiles[q];
    const std::string key = "param_profile " + std::to_string(q) + ".";
    int i = index_of(ps, p.name);
    if (i < 0)
      fail(sc, key + "name", "'" + p.name + "' is not a parameter of '" + sc.model +
                                         "' (parameters: " + (ps.empty() ? "none" : join(ps)) + ")");
    if (p.over != "t" && p.over != indep)
      fail(sc, key + "over", "'" + p.over + "': expected \"t\" or \"" + indep + "\"");
    st.profile_param.push_back(i);
  }
  for (std::size_t q = 0; q < sc.obstacles.size(); ++q) {
    const Obstacle& o = sc.obstacles[q];
    const std::string key = "obstacle " + std::to_string(q) + ".";
    int i = index_of(xs, o.state);
    if (i < 0) fail(sc, key + "state", "'" + o.state + "' is not a state of '" + sc.model + "'");
    if (o.over != "t" && o.over != indep)
      fail(sc, key + "over", "'" + o.over + "': expected \"t\" or \"" + indep + "\"");
    st.obstacle_state.push_back(i);
  }
  for (const std::string& w : sc.success.wrap) {
    int i = index_of(xs, w);
    if (i < 0) fail(sc, "success.wrap", "'" + w + "' is not a state of '" + sc.model + "'");
    st.wrap.push_back(i);
  }

  // The estimate vector: the estimator's states, or the (noisy) plant state.
  std::vector<std::string> est_x = xs;
  FaultChannels channels;  // the names of the signals a [[fault]] may corrupt
  channels.measurement = xs;
  bool est_named = true;
  if (st.estimator) {
    const rtigen_solver_interface& e = *st.estimator;
    Signals es = solver_signals(e, reg);
    est_named = es.named;
    est_x = es.named ? es.x : names_of(nullptr, e.nx, "xhat");
    const int ny_meas = e.nyN > 0 ? e.nyN : e.ny;  // MHE feedback reads the terminal size
    channels.measurement.clear();
    if (!sc.measured_outputs.empty()) {
      const std::string mm = sc.measurement_model.empty() ? (e.model ? e.model : "") : sc.measurement_model;
      st.meas_model = reg.model(mm);
      if (!st.meas_model)
        fail(sc, "measurement.model", "unknown measurement model '" + mm + "'");
      auto ot = reg.outputs.find(mm);
      for (const std::string& o : sc.measured_outputs) {
        if (ot == reg.outputs.end() || !ot->second.count(o))
          fail(sc, "measurement.outputs", "'" + o + "' is not a registered output of '" + mm + "'");
        st.meas_outputs.push_back(ot->second.at(o));
        st.measurement_size += ot->second.at(o).ny;
        const int ny = ot->second.at(o).ny;  // "imu[0]", ..., or "position" for one value
        for (int i = 0; i < ny; ++i)
          channels.measurement.push_back(ny == 1 ? o : o + "[" + std::to_string(i) + "]");
      }
      const rtigen_model_interface& mmi = *st.meas_model;
      for (const std::string& n : names_of(mmi.state_names, mmi.nx, "x")) {
        int i = index_of(xs, n), j = index_of(ps, n);
        st.meas_x_from.push_back(i >= 0 ? i : j >= 0 ? -(j + 2) : -1);
      }
      for (const std::string& n : names_of(mmi.control_names, mmi.nu, "u"))
        st.meas_u_from.push_back(index_of(us, n));
      for (const std::string& n : names_of(mmi.param_names, mmi.np, "p"))
        st.meas_p_from.push_back(index_of(ps, n));
      if (st.measurement_size != ny_meas)
        fail(sc, "measurement.outputs", "give " + std::to_string(st.measurement_size) +
                                           " measurements, the estimator '" + sc.estimator +
                                           "' expects " + std::to_string(ny_meas));
      expect_size(sc, "noise.sensor_sigma", sc.sensor_sigma, st.measurement_size,
                  "one per measured output value");
    }
    for (const std::string& name : sc.measured_states) {
      int i = index_of(xs, name);
      if (i < 0)
        fail(sc, "measurement.states", "'" + name + "' is not a state of '" + sc.model + "'");
      st.measured.push_back(i);
    }
    if (st.meas_outputs.empty()) {
      if (sc.measured_states.empty())
        for (int i = 0; i < m.nx; ++i) st.measured.push_back(i);
      if (static_cast<int>(st.measured.size()) != ny_meas)
        fail(sc, "measurement.states", "measures " + std::to_string(st.measured.size()) +
                                           " states, the estimator '" + sc.estimator + "' expects " +
                                           std::to_string(ny_meas) + " measurements");
      expect_size(sc, "noise.sensor_sigma", sc.sensor_sigma, st.measured.size(),
                  "one per measured state");
      st.measurement_size = static_cast<int>(st.measured.size());
      for (int i : st.measured) channels.measurement.push_back(xs[i]);
    }
    if (auto it = reg.extras.find(e.name ? e.name : ""); it != reg.extras.end())
      st.est_extras = it->second;
    if (sc.max_qp_iterations > 0 && !st.est_extras.set_max_qp_iterations)
      fail(sc, "scenario.max_qp_iterations", "the estimator '" + sc.estimator + "' has no QP cap to set");
    if (const rtigen_model_interface* em = e.model ? reg.model(e.model) : nullptr;
        em && em->f && em->nx == e.nx && em->nu <= e.nu && em->np == e.np)
      st.est_model = em;
    st.est_p_plant.assign(e.np, -1);
    if (es.named)
      for (int i = 0; i < e.np; ++i) st.est_p_plant[i] = index_of(ps, es.p[i]);
    else if (const rtigen_model_interface* em = e.model ? reg.model(e.model) : nullptr; em && em->np == e.np)
      for (int i = 0; i < e.np; ++i)
        st.est_p_plant[i] = index_of(ps, names_of(em->param_names, em->np, "p")[i]);
    st.est_u_from = map_signals(sc, "scenario.estimator", es, es.named ? es.u : names_of(nullptr, e.nu, "u"),
                                us, true, true, "estimator controls");
    expect_size(sc, "initial.xhat", sc.xhat0, e.nx, "the estimator's states");
    channels.u_applied = es.named ? es.u : names_of(nullptr, e.nu, "u");
  } else {
    if (!sc.measured_outputs.empty())
      fail(sc, "measurement.outputs", "only with an estimator");
    if (!sc.params_from_estimate.empty())
      fail(sc, "scenario.params_from_estimate", "only with an estimator");
    if (!sc.measured_states.empty())
      fail(sc, "measurement.states", "only with an estimator (without one, the controller "
                                     "gets the whole state plus [noise] sensor_sigma)");
    expect_size(sc, "noise.sensor_sigma", sc.sensor_sigma, m.nx, "one per state: " + join(xs));
    if (!sc.xhat0.empty()) fail(sc, "initial.xhat", "only with an estimator");
  }
  st.estimate_size = static_cast<int>(est_x.size());
  st.estimate_names = est_x;
  for (const std::string& n : est_x) {
    int i = index_of(xs, n), j = index_of(ps, n);
    st.est_truth.push_back(i >= 0 ? i : j >= 0 ? -(j + 2) : -1);
  }
  for (const EstimateGroup& g : sc.estimate_groups) {
    std::vector<int> idx;
    for (const std::string& n : g.states) {
      int i = index_of(est_x, n);
      if (i < 0 || st.est_truth[i] == -1)
        fail(sc, "estimate_group.states", "'" + n + "' is not an estimate with a known truth");
      idx.push_back(i);
    }
    st.group_index.push_back(idx);
  }

  if (st.controller) {
    const rtigen_solver_interface& c = *st.controller;
    Signals cs = solver_signals(c, reg);
    auto cx = cs.named ? cs.x : names_of(nullptr, c.nx, "x");
    auto cu = cs.named ? cs.u : names_of(nullptr, c.nu, "u");
    st.ctrl_x_from = map_signals(sc, "scenario.controller", cs, cx, est_x, est_named, false,
                                 "controller states");
    channels.x0 = cx;
    Signals plant_sig{xs, us, ps, true};
    st.plant_u_from = map_signals(sc, "scenario.controller", plant_sig, us, cu, cs.named, false,
                                  "plant controls");
    expect_size(sc, "reference.yref", sc.yref, c.ny, "the controller's stage residual size");
    expect_size(sc, "reference.yref_terminal", sc.yref_terminal, c.nyN,
                "the controller's terminal residual size");
    st.ctrl_params.assign(c.np, 0.0);
    if (cs.named)
      for (const auto& [name, value] : sc.params)
        if (int i = index_of(cs.p, name); i >= 0) st.ctrl_params[i] = value;
    st.ctrl_p_plant.assign(c.np, -1);
    st.ctrl_p_from_est.assign(c.np, -1);
    if (cs.named)
      for (int i = 0; i < c.np; ++i) st.ctrl_p_plant[i] = index_of(ps, cs.p[i]);
    for (const std::string& n : sc.params_from_estimate) {
      int i = cs.named ? index_of(cs.p, n) : -1, j = index_of(st.estimate_names, n);
      if (i < 0) fail(sc, "scenario.params_from_estimate", "'" + n + "' is not a parameter of the controller");
      if (j < 0) fail(sc, "scenario.params_from_estimate", "'" + n + "' is not an estimated state");
      st.ctrl_p_from_est[i] = j;
    }
    if (auto it = reg.extras.find(c.name ? c.name : ""); it != reg.extras.end())
      st.ctrl_extras = it->second;
    if (sc.max_qp_iterations > 0 && !st.ctrl_extras.set_max_qp_iterations)
      fail(sc, "scenario.max_qp_iterations", "the controller '" + sc.controller + "' has no QP cap to set");
    if (!sc.constraint_lower.empty() && static_cast<int>(sc.constraint_lower.size()) != c.nh)
      fail(sc, "limits.constraint_lower", "has " + std::to_string(sc.constraint_lower.size()) +
                                              " values, the controller has " + std::to_string(c.nh) +
                                              " path constraints");
    for (const Obstacle& o : sc.obstacles)
      if (o.constraint >= c.nh)
        fail(sc, "obstacle.constraint", std::to_string(o.constraint) + ": the controller has " +
                                            std::to_string(c.nh) + " path constraints");
    for (const Obstacle& o : sc.obstacles)
      if (o.constraint >= 0 && sc.constraint_lower.empty())
        fail(sc, "obstacle.constraint", "needs [limits] constraint_lower / constraint_upper "
                                        "(the bounds of the stages the obstacle does not touch)");
  } else {
    if (!sc.yref.empty() || !sc.yref_terminal.empty())
      fail(sc, "reference.yref", "a reference needs a controller (controller = \"none\")");
  }
  for (const auto& [name, value] : sc.params) {
    bool used = index_of(ps, name) >= 0;
    if (st.controller) {
      Signals cs = solver_signals(*st.controller, reg);
      used = used || index_of(cs.p, name) >= 0;
    }
    if (!used)
      fail(sc, "params." + name, "not a parameter of the plant '" + sc.model + "'" +
                                     (ps.empty() ? std::string(" (it has none)")
                                                 : " (parameters: " + join(ps) + ")"));
  }
  st.measurement_names = channels.measurement;
  st.fault_entry = resolve_faults(sc, channels, st.fault_entry_name);
  check_integer(sc, reg, st);
  return st;
}

}  // namespace rtigen::sim
