#include "faults.hpp"

#include <algorithm>

namespace rtigen::sim {

const std::vector<std::string>& FaultChannels::of(const std::string& channel) const {
  return channel == "u_applied" ? u_applied : channel == "x0" ? x0 : measurement;
}

std::vector<int> resolve_faults(const Scenario& sc, const FaultChannels& channels,
                                std::vector<std::string>& entry_names) {
  std::vector<int> entry;
  entry_names.clear();
  for (const Fault& f : sc.faults) {
    const std::vector<std::string>& names = channels.of(f.channel);
    auto fail = [&](const std::string& key, const std::string& what) {
      throw ScenarioError(sc.where(f.key + "." + key) + what);
    };
    if (names.empty())
      fail("channel", "\"" + f.channel + "\": this loop has no such signal (" +
                          (f.channel == "x0" ? "no controller" : "no estimator") + ")");
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    if (!f.name.empty()) {
      auto it = std::find(names.begin(), names.end(), f.name);
      if (it == names.end())
        fail("name", "'" + f.name + "' is not an entry of the " + f.channel + " (entries: " + known + ")");
      entry.push_back(static_cast<int>(it - names.begin()));
    } else {
      if (f.index >= static_cast<int>(names.size()))
        fail("index", std::to_string(f.index) + ": the " + f.channel + " has " +
                          std::to_string(names.size()) + " entries (" + known + ")");
      entry.push_back(f.index);
    }
    entry_names.push_back(entry.back() < 0 ? "all" : names[entry.back()]);
  }
  return entry;
}

bool FaultInjector::apply(const std::string& channel, long k, double* v, std::size_t n) {
  bool active = false;
  std::vector<double>& before = delivered_[channel];
  for (std::size_t q = 0; q < faults_.size(); ++q) {
    const Fault& f = faults_[q];
    if (f.channel != channel || k < f.start || k >= f.start + f.samples) continue;
    active = true;
    const int e = entry_[q];
    if (f.kind == "zero_frame") std::fill(v, v + n, 0.0);
    else if (f.kind == "value") v[e] = f.value;
    else if (f.kind == "offset") v[e] += f.value;
    else if (f.kind == "stale" && before.size() == n) std::copy(before.begin(), before.end(), v);
  }
  before.assign(v, v + n);
  return active;
}

}  // namespace rtigen::sim
