// The readers' error paths that fuzzing and fault injection showed: each input is
// rejected with a located message of the reader's own type (never a library's exception),
// or accepted where it is well formed. The QP file's cases are in tests/qp/test_qp_cli.cpp.
#include <gtest/gtest.h>

#include <string>

#include "dsl/frontend.hpp"
#include "scenario.hpp"

namespace {

const std::string kScenario =
    "[scenario]\nname = \"s\"\nmodel = \"m\"\ncontroller = \"c\"\nsample_time = 0.1\n"
    "duration = 1\n[initial]\nx = [0]\n";

std::string scenario_error(const std::string& text) {
  try {
    rtigen::sim::parse_scenario(text, "t.toml");
  } catch (const rtigen::sim::ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(ReaderErrors, ScenarioBaseIsAccepted) { EXPECT_EQ(scenario_error(kScenario), "no error"); }

// duration / sample_time beyond long's range: refused before llround (undefined there).
TEST(ReaderErrors, ScenarioHugeSampleCountIsLocated) {
  const std::string msg =
      scenario_error(replaced(replaced(kScenario, "0.1", "1e-300"), "duration = 1", "duration = 1e300"));
  EXPECT_EQ(msg.rfind("t.toml:6: [scenario] duration: more than 1e8 samples", 0), 0u) << msg;
}

// A constraint index beyond int is refused, not wrapped to a small index.
TEST(ReaderErrors, ScenarioConstraintIndexIsBounded) {
  const std::string text = kScenario +
                           "[[obstacle]]\nstate = \"x\"\nfrom = 0\nto = 1\nlower = 0\n"
                           "constraint = 4294967297\n";
  const std::string msg = scenario_error(text);
  EXPECT_EQ(msg.rfind("t.toml:14: [obstacle 0] constraint: must be in 0..1000000", 0), 0u) << msg;
}

// Invalid UTF-8 in a TOML string: toml++'s error, with its line and column.
TEST(ReaderErrors, ScenarioNonUtf8IsLocated) {
  const std::string msg = scenario_error(replaced(kScenario, "name = \"s\"", "name = \"s\xff\""));
  EXPECT_EQ(msg.rfind("t.toml:2:", 0), 0u) << msg;
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

// Invalid UTF-8 in a model: the front end's error at its line and column.
TEST(ReaderErrors, DslNonUtf8IsLocated) {
  try {
    rtigen::dsl::parse_string("model m\n  state x\xff\n  der x = 1\nend\n", "f.rti");
    FAIL() << "accepted";
  } catch (const rtigen::dsl::Error& e) {
    EXPECT_EQ(e.loc.file, "f.rti");
    EXPECT_EQ(e.loc.line, 2);
    EXPECT_EQ(e.loc.col, 10);
    EXPECT_NE(e.message.find("UTF-8"), std::string::npos) << e.message;
  }
}

}  // namespace
