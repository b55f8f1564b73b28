// Fuzz driver: the scenario loader (toml++ and the table readers). The text is either
// accepted or rejected with ScenarioError naming the file (or the --set override that is
// wrong); any other exception escapes and counts as a crash. Leading lines
// "#set KEY=VALUE" (TOML comments, so the text stays a scenario) become --set overrides,
// so the fuzzer reaches the override path too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "scenario.hpp"

namespace {

std::vector<std::string> leading_overrides(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (rtigen::fuzz::starts_with(text.substr(at, 5), "#set ")) {
    std::size_t end = text.find('\n', at);
    out.push_back(text.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> sets = leading_overrides(text);
  try {
    rtigen::sim::Scenario sc = rtigen::sim::parse_scenario(text, "fuzz.toml", sets);
    (void)sc;
  } catch (const rtigen::sim::ScenarioError& e) {
    const std::string what = e.what();
    rtigen::fuzz::require(rtigen::fuzz::starts_with(what, "fuzz.toml") ||
                              rtigen::fuzz::starts_with(what, "--set "),
                          "a scenario error that names no place: " + what);
  }
  return 0;
}
