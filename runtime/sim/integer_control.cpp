#include "integer_control.hpp"

#include <algorithm>
#include <cmath>

#include "scenario_check.hpp"

namespace rtigen::sim {

IntegerRounding::IntegerRounding(const Scenario& sc, const Setup& st, int horizon_intervals,
                                 const std::vector<std::string>& plant_control_names)
    : extras_(st.ctrl_extras), output_(st.integer_output), lower_(sc.integer.lower),
      upper_(sc.integer.upper), N_(horizon_intervals) {
  if (!active()) return;
  log.count = extras_.integer_count;
  log.lo = extras_.integer_lo;
  log.dwell = extras_.integer_dwell;
  log.first = extras_.integer_first;
  // the plant's control fed by the first multiplier: "w_gear[0]" -> "w_gear"
  std::string n = "w";
  for (std::size_t j = 0; j < st.plant_u_from.size() && j < plant_control_names.size(); ++j)
    if (st.plant_u_from[j] == log.first) n = plant_control_names[j];
  log.name = n.substr(0, n.find('['));
  log.has_output = output_.f != nullptr;
  y_.assign(std::max(output_.ny, 1), 0.0);
}

void IntegerRounding::round(void* solver, double* u) {
  const int n = log.count, f = log.first;
  for (int i = 0; i < n; ++i) log.w.push_back(u[f + i]);
  int bang = 0;
  for (int k = 0; k < N_ && extras_.get_control; ++k) {
    const double* uk = extras_.get_control(solver, k);
    bool b = uk != nullptr;
    for (int i = 0; b && i < n; ++i) b = std::min(std::abs(uk[f + i]), std::abs(uk[f + i] - 1)) <= 1e-3;
    bang += b;
  }
  log.bangbang.push_back(N_ > 0 ? static_cast<double>(bang) / N_ : std::nan(""));
  int value = 0;
  double gap = std::nan("");
  const int rc = extras_.round_integer(solver, &last_, &since_, &value, &gap);
  log.status.push_back(rc);
  if (rc != 0) value = last_ >= 0 ? log.lo + static_cast<int>(last_) : log.lo;  // a NaN plan: hold
  for (int i = 0; i < n; ++i) u[f + i] = i == value - log.lo ? 1.0 : 0.0;
  log.value.push_back(value);
  log.gap.push_back(gap);
}

double IntegerRounding::entry(const double* x, const double* u, const double* p) {
  output_.f(x, u, p, y_.data());
  const int i = log.value.empty() ? 0 : log.value.back() - log.lo;
  return y_[i];
}

void IntegerRounding::sample(const double* x, const double* u, const double* p) {
  if (!active() || !log.has_output) return;
  log.output.push_back(entry(x, u, p));
}

void IntegerRounding::observe(const double* x, const double* u, const double* p) {
  if (!active() || !log.has_output || log.value.empty()) return;
  const double e = entry(x, u, p);
  log.output_max = std::max(log.output_max, e);
  log.output_min = std::min(log.output_min, e);
  if (upper_) log.max_violation = std::max(log.max_violation, e - *upper_);
  if (lower_) log.max_violation = std::max(log.max_violation, *lower_ - e);
}

}  // namespace rtigen::sim
