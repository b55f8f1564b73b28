#pragma once
// Injected faults ([[fault]] tables, scenario.hpp): the entries they name, resolved
// against a channel's names, and their application to the signals of the closed loop.
#include <map>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace rtigen::sim {

// The names of the entries of each channel a fault can corrupt (empty: the channel does
// not exist in this loop, e.g. "u_applied" without an estimator).
struct FaultChannels {
  std::vector<std::string> measurement, u_applied, x0;
  const std::vector<std::string>& of(const std::string& channel) const;
};

// Per fault, the entry it corrupts (-1: the whole channel), and its name in `names`
// ("all" for the whole channel). Throws ScenarioError
// ("FILE:LINE: [fault K] key: ...") for a channel the loop lacks, an unknown name or an
// index beyond the channel.
std::vector<int> resolve_faults(const Scenario& sc, const FaultChannels& channels,
                                std::vector<std::string>& names);

// Applies the faults active at a sample to a channel's values, in place, in the order of
// the file. A stale channel holds the values it delivered the sample before.
class FaultInjector {
 public:
  FaultInjector(const std::vector<Fault>& faults, const std::vector<int>& entry)
      : faults_(faults), entry_(entry) {}
  // Returns true if a fault was active on this channel at sample k.
  bool apply(const std::string& channel, long k, double* v, std::size_t n);

 private:
  const std::vector<Fault>& faults_;
  const std::vector<int>& entry_;
  std::map<std::string, std::vector<double>> delivered_;  // per channel, the sample before
};

}  // namespace rtigen::sim
