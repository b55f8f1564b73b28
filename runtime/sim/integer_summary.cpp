// The figures and criteria of a run with an integer control (integer_control.hpp): shifts,
// the shortest dwell seen, the bang-bang fraction of the relaxed plans, the integrality
// gap, the per-value output against its bounds; and their log.csv columns.
#include <algorithm>
#include <cmath>
#include <limits>

#include "summary.hpp"

namespace rtigen::sim {

void evaluate_integer(const Scenario& sc, const RunLog& log, nlohmann::ordered_json& summary,
                      std::vector<Criterion>& criteria) {
  const IntegerLog& g = log.integer;
  if (g.count == 0) return;
  using json = nlohmann::ordered_json;
  // shifts, and the samples between two shifts (round_integer counts one interval per
  // call: the dwell is in samples)
  long shifts = 0, shortest = -1, since = -1;
  std::vector<long> per_value(g.count, 0);
  for (std::size_t k = 0; k < g.value.size(); ++k) {
    ++per_value[g.value[k] - g.lo];
    if (k > 0 && g.value[k] != g.value[k - 1]) {
      if (since >= 0) shortest = shortest < 0 ? since : std::min(shortest, since);
      ++shifts;
      since = 0;
    }
    if (since >= 0) ++since;
  }
  double bang = 0, gap_max = 0, gap_sum = 0;
  long fractional_first = 0;
  for (std::size_t k = 0; k < g.bangbang.size(); ++k) {
    bang += g.bangbang[k];
    gap_max = std::max(gap_max, g.gap[k]);
    gap_sum += g.gap[k];
    bool b = true;
    for (int i = 0; i < g.count; ++i) {
      const double w = g.w[k * g.count + i];
      b = b && std::min(std::abs(w), std::abs(w - 1)) <= 1e-3;
    }
    fractional_first += !b;
  }
  const double n = std::max<double>(1.0, static_cast<double>(g.bangbang.size()));
  json j = {{"control", g.name}, {"values", json::array()}, {"dwell_samples", g.dwell},
            {"shifts", shifts}, {"min_samples_between_shifts", shortest < 0 ? json() : json(shortest)},
            {"samples_per_value", per_value},
            {"bangbang_fraction_of_horizon", bang / n},
            {"fractional_first_interval_samples", fractional_first},
            {"integrality_gap_max", gap_max}, {"integrality_gap_mean", gap_sum / n}};
  for (int i = 0; i < g.count; ++i) j["values"].push_back(g.lo + i);
  const bool dwell_ok = shortest < 0 || shortest >= g.dwell;
  if (g.dwell > 0)
    criteria.push_back({"integer_dwell", dwell_ok,
                        shortest < 0 ? "at most one shift"
                                     : std::to_string(shortest) + (dwell_ok ? " >= " : " < ") +
                                           std::to_string(g.dwell) + " samples between shifts"});
  if (g.has_output) {
    j["output"] = sc.integer.output;
    j["output_max"] = g.output_max;
    j["output_min"] = g.output_min;
    j["output_lower"] = sc.integer.lower ? json(*sc.integer.lower) : json();
    j["output_upper"] = sc.integer.upper ? json(*sc.integer.upper) : json();
    j["output_max_violation"] = g.max_violation;
    if (sc.integer.lower || sc.integer.upper) {
      const bool ok = g.max_violation <= sc.integer.max_violation;
      criteria.push_back({"integer_output_bounds", ok,
                          "'" + sc.integer.output + "' in the applied value: violation " + fmt(g.max_violation) +
                              (ok ? " <= " : " > ") + fmt(sc.integer.max_violation) +
                              " on every plant substep"});
    }
  }
  summary["integer"] = j;
}

void integer_csv_header(const IntegerLog& g, std::ostream& out) {
  if (g.count == 0) return;
  out << "," << g.name.substr(g.name.rfind("w_") == 0 ? 2 : 0) << "_applied";
  for (int i = 0; i < g.count; ++i) out << ",relaxed_" << g.name << "[" << i << "]";
  out << ",integrality_gap,bangbang_fraction";
  if (g.has_output) out << ",integer_output";
}

void integer_csv_row(const IntegerLog& g, long k, std::ostream& out) {
  if (g.count == 0) return;
  const std::size_t r = static_cast<std::size_t>(k);
  if (r >= g.value.size()) {  // a sample without a controller's feedback
    for (int i = 0; i < g.count + 3 + g.has_output; ++i) out << ",nan";
    return;
  }
  out << "," << g.value[r];
  for (int i = 0; i < g.count; ++i) out << "," << g.w[r * g.count + i];
  out << "," << g.gap[r] << "," << g.bangbang[r];
  if (g.has_output) out << "," << (r < g.output.size() ? g.output[r] : std::nan(""));
}

}  // namespace rtigen::sim
